// hydroid diagnose CONFIG.json [-o EXTENDED_PARAMS.json] [--json REPORT.json] [--report DIR] [--force]
// What the simulation gets wrong and which physical effect is missing (ident/diagnosis/diagnose.h):
// fits the baseline of a whole-system fit configuration ("model": "system", with at least one
// validation experiment), runs the residual diagnostics, refits every candidate effect the system
// supports and the model lacks (two at a time), measures the gain on validation data (NRMSE, fit %,
// BIC, likelihood-ratio and F tests), accepts the best significant one and repeats. Prints a short
// summary; writes the extended model's parameter file, optionally the JSON report and an HTML report.
// Under `mpirun -n N` (a build with HYDROID_WITH_MPI) every rank runs the diagnosis and the
// candidate refits of each round are spread over the ranks (apps/mpi_task_runner.h; --threads then
// counts per rank); rank 0 alone prints and writes, the same files as one process would.
// Exit 0 whatever the verdict ("no significant discrepancy" is a result), 2 on bad input, 3 if the
// baseline fit fails.

#include <filesystem>
#include <iostream>
#include <string>

#include "apps/command_ranks.h"
#include "apps/command_registry.h"
#include "ident/core/input_error.h"
#include "ident/diagnosis/diagnose.h"
#include "ident/fit/fit_config.h"
#include "ident/io/output_file.h"
#include "ident/params/parameter_set.h"
#include "ident/report/from_diagnosis.h"
#include "ident/report/html_report.h"

namespace hydroid {
namespace {

struct DiagnoseArgs {
  std::string config;
  std::string output;
  std::string json;
  std::string report;
  bool force = false;
  bool quiet = false;
  int threads = 2;
  int max_accepted = 3;
  std::vector<std::string> candidates;
};

std::string default_output(const std::string& config) {
  std::filesystem::path p(config);
  return (p.parent_path() / (p.stem().string() + ".extended.params.json")).string();
}

int run_diagnose(const DiagnoseArgs& args) {
  if (args.config.empty()) throw InputError("hydroid diagnose: a configuration file is required");
  const fit::FitConfig config = fit::read_fit_config(args.config);
  const std::string output = args.output.empty() ? default_output(args.config) : args.output;
  check_may_write(output, args.force);
  if (!args.json.empty()) check_may_write(args.json, args.force);
  if (!args.report.empty()) check_may_create_directory(args.report, args.force);

  diagnosis::DiagnoseOptions options;
  options.threads = args.threads;
  options.max_accepted = args.max_accepted;
  options.candidates = diagnosis::effects_from_names(args.candidates, "--candidates");
  const CommandRanks ranks;  // under mpirun: rank 0 alone prints and writes
  options.task_runner = ranks.task_runner();
  if (!args.quiet && ranks.writes()) options.progress = &std::cerr;
  const diagnosis::DiagnosisResult result = diagnosis::diagnose_configuration(config, options);
  if (!ranks.writes()) return 0;

  std::cout << diagnosis::format_summary(result);
  if (result.final_model.parameter_set) write_parameter_set(*result.final_model.parameter_set, output, args.force);
  if (!args.json.empty()) write_file_atomically(args.json, diagnosis::to_json(result).dump(2) + "\n", args.force);
  if (!args.report.empty()) {
    ReportData report = diagnosis_report(result, "hydroid diagnose: " + result.system);
    if (result.final_model.parameter_set) {
      report.parameters = result.final_model.parameter_set->parameters;
      report.provenance.datasets = result.final_model.parameter_set->datasets;
    }
    report.provenance.configuration = config.json;
    ReportOptions ro;
    ro.force = args.force;
    write_report(report, args.report, ro);
  }
  std::cout << "wrote " << output << (args.json.empty() ? "" : ", " + args.json)
            << (args.report.empty() ? "" : " and report " + args.report) << "\n";
  return 0;
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<DiagnoseArgs>();
  app.add_option("config", args->config, "whole-system fit configuration with a validation experiment (JSON)");
  app.add_option("-o,--output", args->output, "extended model's parameter file (default: CONFIG stem + .extended.params.json)");
  app.add_option("--json", args->json, "write the diagnosis report as JSON");
  app.add_option("--report", args->report, "also write an HTML report into this directory");
  app.add_option("--threads", args->threads, "candidate refits in parallel (default 2)");
  app.add_option("--max-effects", args->max_accepted, "effects added at most (default 3)");
  app.add_option("--candidates", args->candidates, "effects to try, comma-separated (default: every effect the system supports)")
      ->delimiter(',');
  app.add_flag("--quiet", args->quiet, "no progress lines on stderr");
  app.add_flag("--force", args->force, "replace existing output files / report directory");
  return [args] { return run_diagnose(*args); };
}

const bool registered = register_command(
    {"diagnose", "Find the physical effect a model misses (residual diagnostics, candidate refits, BIC)", setup});

}  // namespace
}  // namespace hydroid
