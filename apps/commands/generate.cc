// hydroid generate SPEC.json -o DIR [--force]
// A synthetic experiment from a registered system (ident/generate/generate_spec.h): designed inputs,
// known parameters, Rosenbrock reference simulation on a finer grid, sensor noise/offset/
// quantisation from a fixed seed. Writes DIR/NAME.csv, DIR/NAME.json (sidecar) and
// DIR/NAME.truth.json (parameters and effects used, seed; no fit reads it).

#include <iostream>
#include <memory>
#include <string>

#include "apps/command_registry.h"
#include "ident/generate/generate_spec.h"
#include "ident/generate/signals.h"
#include "ident/simulation/simulate_experiment.h"
#include "ident/simulation/system_registry.h"

namespace hydroid {
namespace {

struct GenerateArgs {
  std::string spec;
  std::string directory;
  bool force = false;
  double max_points = kDefaultMaxGeneratePoints;
};

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  app.add_option("SPEC", args->spec, "generate spec (.json): system, parameters, inputs, sensors, seed")->required();
  app.add_option("-o,--output", args->directory, "existing output folder for NAME.csv, NAME.json, NAME.truth.json")
      ->required();
  app.add_flag("--force", args->force, "replace existing output files");
  app.add_option("--max-points", args->max_points,
                 "refuse a spec needing more integration points than this (checked before the simulation starts)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.footer([] {
    return "Spec keys: name, description, system, mode, parameters (file or {name: SI value}), effects, duration [s],\n"
           "sample_rate [Hz], seed (integer), inputs {NAME: signal}, sensors {CHANNEL: {noise, offset, quantisation,\n"
           "sample_rate}}, outputs [names], simulation {integrator, tolerance, oversampling, step}.\n"
           "Signal types: " +
           signal_type_names() +
           ".\nThe system is integrated with the Rosenbrock reference on a grid `oversampling` (default 10) times finer\n"
           "than the samples, so data are not made by the fixed-step RK4 that fits use.\n"
           "Registered systems: " +
           registered_system_names() + "\n";
  });
  return [args]() {
    GenerateSpec spec = read_generate_spec(args->spec);
    spec.max_points = args->max_points;
    check_generated_dataset_outputs(spec.name, args->directory, args->force);
    const GeneratedDataset dataset = generate_dataset(spec);
    write_generated_dataset(dataset, args->directory, args->force);
    std::cout << "generated " << spec.name << ": " << dataset.experiment.size() << " samples, "
              << dataset.experiment.signals.size() << " channels (" << describe(dataset.report) << "); wrote "
              << args->directory << "/" << spec.name << ".csv, .json, .truth.json\n";
    return 0;
  };
}

const bool registered =
    register_command({"generate", "Generate a synthetic experiment from a registered system (truth kept apart)", setup});

}  // namespace
}  // namespace hydroid
