// hydroid fit CONFIG.json [-o PARAMS.json] [--report DIR] [--quiet] [--force] [--list-models]
// Time-domain fit with Ceres (ident/fit/fit_engine.h): validates the configuration against the model
// and the data before any work (exit 2 naming file:line:column and the JSON pointer), runs the
// global stage, the local solve and the uncertainty analysis, prints the summary (parameters with
// standard errors, warnings, quality on estimation and validation data) and writes the parameter
// file. A fit that fails exits 3 with the reason. The configuration's "model" names the fit kind
// (ident/fit/fit_kind.h; ident/fit_kinds/ registers them): a component, "system" (the whole-system
// fit by simulation error) or "frequency" (one stage of the paper's appendix fitted to an FRF).
// Under `mpirun -n N` (a build with HYDROID_WITH_MPI) every rank runs the fit and a multistart's
// starts are spread over the ranks (apps/mpi_task_runner.h); rank 0 alone prints and writes.

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "apps/command_ranks.h"
#include "apps/command_registry.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_kind.h"
#include "ident/io/output_file.h"
#include "ident/params/parameter_set.h"
#include "ident/report/from_fit_run.h"
#include "ident/report/html_report.h"

namespace hydroid {
namespace {

struct FitArgs {
  std::string config;
  std::string output;
  std::string report;
  bool quiet = false;
  bool force = false;
  bool list_models = false;
};

std::string default_output(const std::string& config) {
  std::filesystem::path p(config);
  return (p.parent_path() / (p.stem().string() + ".params.json")).string();
}

int run_fit_command(const FitArgs& args) {
  if (args.list_models) {
    for (const auto& [name, description] : fit::fit_model_names()) std::cout << name << "  " << description << "\n";
    return 0;
  }
  if (args.config.empty()) throw InputError("hydroid fit: a configuration file is required (hydroid fit CONFIG.json)");
  const fit::FitConfig config = fit::read_fit_config(args.config);
  const fit::FitKind& kind = fit::fit_kind(config.model, config.locator, "/model");
  const std::string output = args.output.empty() ? default_output(args.config) : args.output;
  check_may_write(output, args.force);
  if (!args.report.empty()) check_may_create_directory(args.report, args.force);

  fit::FitRunOptions options;
  const CommandRanks ranks;  // under mpirun: rank 0 alone prints and writes
  options.task_runner = ranks.task_runner();
  if (!args.quiet && ranks.writes() && isatty(STDOUT_FILENO)) options.progress = &std::cout;
  const fit::FitRun run = kind.run(config, options);
  if (!ranks.writes()) return 0;

  write_parameter_set(run.parameters, output, args.force);
  if (args.quiet) {
    for (const auto& w : run.warnings) std::cout << "warning: " << w << "\n";
  } else {
    std::cout << run.summary;
  }
  if (!args.report.empty()) {
    ReportOptions report_options;
    report_options.force = args.force;
    write_report(fit_run_report(run), args.report, report_options);
  }
  std::cout << "wrote " << output << (args.report.empty() ? "" : " and report " + args.report) << "\n";
  return 0;
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<FitArgs>();
  app.add_option("config", args->config, "fit configuration (JSON; README \"Fitting\")");
  app.add_option("-o,--output", args->output, "parameter file to write (default: CONFIG stem + .params.json)");
  app.add_option("--report", args->report, "also write an HTML report into this directory");
  app.add_flag("--quiet", args->quiet, "no progress lines and no summary tables (warnings only)");
  app.add_flag("--force", args->force, "replace an existing parameter file / report directory");
  app.add_flag("--list-models", args->list_models, "list the models hydroid fit knows and exit");
  return [args] { return run_fit_command(*args); };
}

const bool registered = register_command({"fit", "Fit model parameters to experiments (Ceres; time domain, or frequency domain with \"model\": \"frequency\")", setup});

}  // namespace
}  // namespace hydroid
