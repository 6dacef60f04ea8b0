// hydroid export PARAMS.json --format json|matlab|modelica [-o OUT] [--force]
// Reads a parameter file (strictly: a bad file exits 2 naming file:line:column) and writes it as the
// normalised JSON file, an Octave/MATLAB script or a Modelica record (ident/export/export.h), to
// standard output or to OUT. OUT is never replaced without --force (exit 2, file unchanged).

#include <iostream>
#include <memory>
#include <string>

#include "apps/command_registry.h"
#include "ident/export/export.h"
#include "ident/io/output_file.h"
#include "ident/params/parameter_set.h"

namespace hydroid {
namespace {

struct ExportArgs {
  std::string input;
  std::string format;
  std::string output;
  bool force = false;
};

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  app.add_option("params", args->input, "parameter file (JSON) written by a fit or by hand")->required();
  app.add_option("--format", args->format, "json (normalised parameter file), matlab (Octave/MATLAB script) or "
                                           "modelica (record)")
      ->required()
      ->check(CLI::IsMember({"json", "matlab", "modelica"}));
  app.add_option("-o,--output", args->output, "output file (default: standard output)");
  app.add_flag("--force", args->force, "replace OUT if it exists");
  return [args] {
    if (!args->output.empty()) check_may_write(args->output, args->force);
    const ParameterSet set = read_parameter_set(args->input);
    const std::string text = export_parameter_set(set, parse_export_format(args->format));
    if (args->output.empty()) {
      std::cout << text << std::flush;
    } else {
      write_file_atomically(args->output, text, args->force);
    }
    return 0;
  };
}

const bool registered = register_command(
    {"export", "Write a parameter file as normalised JSON, an Octave/MATLAB script or a Modelica record", setup});

}  // namespace
}  // namespace hydroid
