// datasets_generate SPEC.json -o DIR [--force]: `hydroid generate` as a test tool
// (scripts/make-datasets, tests/datasets/datasets_test.cc).
// datasets_generate --nominal SYSTEM --effects E1,E2,... -o FILE [--force]: the nominal parameter
// file of SYSTEM, the table defaults through the parameter-set API (make_parameter_set,
// write_parameter_set) with every declared effect switched on or off as listed.
//
// The --nominal mode is this tool's own (hydroid has no command for it); the SPEC mode runs
// exactly the library functions `hydroid generate` runs (read_generate_spec, generate_dataset,
// write_generated_dataset), so its files are the same bytes.

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "ident/core/input_error.h"
#include "ident/generate/generate_spec.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/simulate_experiment.h"
#include "ident/simulation/system_registry.h"

int main(int argc, char** argv) {
  std::string spec_path, directory, nominal, effects;
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "-o" || a == "--output") && i + 1 < argc) {
      directory = argv[++i];
    } else if (a == "--nominal" && i + 1 < argc) {
      nominal = argv[++i];
    } else if (a == "--effects" && i + 1 < argc) {
      effects = argv[++i];
    } else if (a == "--force") {
      force = true;
    } else if (spec_path.empty() && !a.empty() && a[0] != '-') {
      spec_path = a;
    } else {
      std::cerr << "usage: datasets_generate SPEC.json -o DIR [--force]\n";
      return 2;
    }
  }
  if (!nominal.empty() && !directory.empty()) {
    try {
      const hydroid::SystemEntry* entry = hydroid::find_system(nominal);
      if (entry == nullptr) throw hydroid::InputError("unknown system '" + nominal + "'");
      const hydroid::SystemDeclaration& d = entry->declaration();
      hydroid::ParameterSet set = hydroid::make_parameter_set(d.name, d.parameters.data(), d.parameters.size());
      set.created = "";  // reproducible file (no time stamp)
      std::string list = "," + effects + ",";
      for (const hydroid::EffectInfo& e : d.effects) {
        const std::string name = hydroid::effect_name(e.effect);
        set.effects[name] = list.find("," + name + ",") != std::string::npos;
        if (set.effects[name]) list.erase(list.find("," + name + ","), name.size() + 1);
      }
      if (list.find_first_not_of(',') != std::string::npos)
        throw hydroid::InputError("effects not supported by " + nominal + ": " + list + " (supported: " +
                                  d.effect_names() + ")");
      hydroid::write_parameter_set(set, directory, force);
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    }
  }
  if (spec_path.empty() || directory.empty()) {
    std::cerr << "usage: datasets_generate SPEC.json -o DIR [--force]\n";
    return 2;
  }
  try {
    const hydroid::GenerateSpec spec = hydroid::read_generate_spec(spec_path);
    const hydroid::GeneratedDataset dataset = hydroid::generate_dataset(spec);
    hydroid::write_generated_dataset(dataset, directory, force);
    std::cout << "generated " << spec.name << ": " << dataset.experiment.size() << " samples ("
              << hydroid::describe(dataset.report) << ")\n";
    return 0;
  } catch (const hydroid::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
