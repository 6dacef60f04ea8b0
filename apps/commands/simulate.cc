// hydroid simulate PARAMS.json --input IN.csv -o OUT.csv [--integrator rk4|rosenbrock] [--step H]
//                  [--mode MODE] [--structure OPTION=CHOICE] [--defaults] [--map COL=NAME]
//                  [--unit COL=UNIT] [--force]
// Runs the system named by the parameter file's "model" (ident/simulation/system_registry.h), with
// the file's effects, structure (e.g. "opening_interpolation", as the fit that wrote it had; a
// --structure flag overrides) and parameters, on the input signals of IN (by standard name, SI), and writes
// t plus every declared output of the system to OUT.csv (contract CSV, SI, ident/data/csv_writer.h)
// and its sidecar OUT.json (description, rig, reference, SI units); neither is replaced without --force.
// Bad input exits 2; a simulation that diverges exits 3 naming the time and the state.

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/column_flags.h"
#include "apps/command_registry.h"
#include "ident/core/run_failure.h"
#include "ident/data/csv_writer.h"
#include "ident/data/experiment.h"
#include "ident/data/units.h"
#include "ident/io/output_file.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/simulate_experiment.h"
#include "ident/simulation/system_registry.h"

namespace hydroid {
namespace {

struct SimulateArgs {
  std::string params;
  std::string input;
  std::string output;
  std::string integrator = "rk4";
  double step = 0.0;
  std::string mode;
  std::vector<std::string> structure;  ///< OPTION=CHOICE
  bool defaults = false;
  ColumnFlags columns;  ///< --map, --unit
  bool force = false;
};

std::string systems_help() {
  std::string text = "Systems:\n";
  const auto systems = registered_systems();
  if (systems.empty()) text += "  (none registered in this build)\n";
  for (const SystemEntry* entry : systems) {
    const SystemDeclaration& d = entry->declaration();
    text += "  " + entry->name + ": " + entry->summary + "\n    modes: " + d.mode_names() +
            "\n    inputs: " + d.input_names() + "\n    outputs: " + d.output_names() +
            "\n    effects: " + d.effect_names() + "\n";
    for (const StructureOption& o : d.structure) {
      std::string choices;
      for (const auto& c : o.choices) choices += (choices.empty() ? "" : " | ") + c;
      text += "    structure " + o.name + ": " + choices + " (" + o.description + ")\n";
    }
  }
  return text;
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  app.add_option("PARAMS", args->params, "parameter file (.json): \"model\" names the system, plus effects and values")
      ->required();
  app.add_option("--input,-i", args->input, "data file with the input signals (.csv with optional sidecar, or .mat)")
      ->required();
  app.add_option("-o,--output", args->output, "output CSV: t and every output of the system, SI")->required();
  app.add_option("--integrator", args->integrator,
                 "rk4 (fixed step, what fits use; default) or rosenbrock (adaptive stiff reference, "
                 "tolerances 1e-8 on state/scale)")
      ->check(CLI::IsMember({"rk4", "rosenbrock"}));
  app.add_option("--step", args->step,
                 "rk4 step [s], rounded down to a divisor of each sample interval. Default (0): automatic, "
                 "h = 2 / |lambda|max from the eigenvalues of the system's Jacobian at its initial state "
                 "(RK4 is stable for |lambda| h <= 2.6), rounded down to a divisor of the sample period")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--mode", args->mode, "operating mode of the system (default: its first mode; see list below)");
  app.add_option("--structure", args->structure,
                 "structure option of the system as OPTION=CHOICE (e.g. opening_interpolation=linear), over the "
                 "parameter file's \"structure\"; repeatable");
  app.add_flag("--defaults", args->defaults,
               "take the parameter table's default for parameters the file does not give (else an error)");
  args->columns.add_to(app, "input file");
  app.add_flag("--force", args->force, "replace OUT if it exists");
  app.footer([] { return systems_help(); });

  return [args]() {
    check_may_write(args->output, args->force);
    const std::string sidecar_path = std::filesystem::path(args->output).replace_extension(".json").string();
    check_may_write(sidecar_path, args->force);
    const ParameterSet set = read_parameter_set(args->params);
    std::map<std::string, std::string> structure;
    for (const auto& text : args->structure) parse_assignment("--structure", text, structure);
    const std::unique_ptr<SimulatedSystem> system = system_for(set, args->mode, structure);
    const std::vector<double> params = flat_parameters(system->declaration(), set, args->defaults);

    const Experiment input = load_experiment(args->input, args->columns.load_options());

    SimulationOptions options;
    options.integrator = integrator_from_name(args->integrator);
    options.step = args->step;
    const SimulationResult result = simulate_experiment(*system, params, input, options);
    if (!result.report.status.ok) throw RunFailure(result.report.status.message);

    CsvWriteOptions csv;
    csv.force = args->force;
    csv.comments = {result.experiment.description,
                    "parameters: " + args->params + " (model " + set.model + ", mode " + system->mode().name +
                        ", effects: " + [&] {
                          std::string on;
                          for (const auto& e : system->effects().names()) on += (on.empty() ? "" : " ") + e;
                          return on.empty() ? std::string("none") : on;
                        }() + [&] {
                          std::string chosen;
                          for (const auto& [option, choice] : system->structure()) chosen += ", " + option + " " + choice;
                          return chosen;
                        }() + ")"};
    // The sidecar (data contract): what made the file, and the SI unit of every column.
    nlohmann::json sidecar;
    sidecar["description"] = "simulation of " + set.model + " (mode " + system->mode().name + ") on the inputs of " +
                             args->input;
    sidecar["rig"] = "simulated: " + set.model;
    sidecar["reference"] = "hydroid simulate " + args->params + " --input " + args->input + " (" +
                           describe(result.report) + ")";
    sidecar["notes"] = "noise-free model outputs, SI";
    nlohmann::json units = nlohmann::json::object();
    for (const Signal& signal : result.experiment.signals)
      if (find_unit(signal.si_unit) != nullptr) units[signal.name] = signal.si_unit;
    sidecar["units"] = units;
    write_csv(args->output, result.experiment, csv);
    write_file_atomically(sidecar_path, sidecar.dump(2) + "\n", args->force);
    std::cout << "simulated " << set.model << " on " << input.size() << " samples of " << args->input << " ("
              << describe(result.report) << "); wrote " << args->output << " and " << sidecar_path << "\n";
    return 0;
  };
}

const bool registered =
    register_command({"simulate", "Simulate a registered system from a parameter file on recorded inputs", setup});

}  // namespace
}  // namespace hydroid
