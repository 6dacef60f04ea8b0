// datasets_generate SPEC.json -o DIR [--force]: `hydroid generate` with every system the bundled
// datasets need linked in (scripts/make-datasets, tests/datasets/datasets_test.cc).
// datasets_generate --nominal SYSTEM --effects E1,E2,... -o FILE [--force]: the nominal parameter
// file of SYSTEM, the table defaults through the parameter-set API (make_parameter_set,
// write_parameter_set) with every declared effect switched on or off as listed.
//
// Why this exists: hydroid_ident is a static library, and a system registered in
// ident/systems/NAME.cc is only linked into an executable that references its anchor
// (ident/simulation/system_registry.cc). Until every bundled system (actuator, table, valve_bench,
// boom) is anchored there, this tool references the anchors itself, and registers `boom`
// (models/systems/boom.h, which has no ident/systems/boom.cc yet) if the registry lacks it.
// It runs exactly the library functions `hydroid generate` runs (read_generate_spec,
// generate_dataset, write_generated_dataset), so its files are the same bytes.

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "ident/core/input_error.h"
#include "ident/generate/generate_spec.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/simulate_experiment.h"
#include "ident/simulation/system_adapter.h"
#include "ident/simulation/system_registry.h"
#include "models/systems/boom.h"

namespace hydroid::system_anchors {
extern const bool actuator;     // ident/systems/actuator.cc
extern const bool table;        // ident/systems/table.cc
extern const bool valve_bench;  // ident/systems/valve_bench.cc
}  // namespace hydroid::system_anchors

namespace {

bool anchors_linked() {
  using namespace hydroid::system_anchors;
  static const bool* const anchors[] = {&actuator, &table, &valve_bench};
  bool all = true;
  for (const bool* a : anchors) all = all && *a;
  return all;
}

void ensure_boom() {
  if (hydroid::find_system("boom") == nullptr)
    hydroid::register_system_type<hydroid::BoomSystem>(
        "excavator boom: supply, 4/3 valve, hoses, cylinder, arm (report)");
}

}  // namespace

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
      if (!anchors_linked()) throw std::logic_error("system registration failed");
      ensure_boom();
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
    if (!anchors_linked()) throw std::logic_error("system registration failed");
    ensure_boom();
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
