// hydroid batch MANIFEST.json [--jobs N] [--quiet] [--gnuplot PROGRAM] [--rank-timeout SECONDS]
// One fit or diagnosis configuration over many recordings (ident/batch, docs/batch.md): each item of
// the manifest runs in-process on a pool of --jobs threads and writes its parameter file / diagnosis
// JSON into the manifest's output folder; an item whose output is newer than its inputs is skipped,
// so a rerun resumes. A failing item is recorded with its message and exit class and the others go
// on. Ends with summary.csv, summary.json and the summary/ page (trends per rig, verdicts), prints the
// drifting parameters, and exits 0 when every item succeeded, else the worst item's exit class
// (2 bad input, 3 a fit that failed). Under `mpirun -n N` (a build with HYDROID_WITH_MPI) rank 0
// hands the items out to ranks 1..N-1 (apps/batch_over_mpi.h) and writes the summary; --jobs is then
// not used (one item per rank at a time). A worker rank silent for --rank-timeout seconds is given
// up and its item retried once on another rank (mpirun --enable-recovery keeps the job alive).

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "apps/command_registry.h"
#ifdef HYDROID_WITH_MPI
#include "apps/batch_over_mpi.h"
#endif
#include "ident/batch/batch_run.h"
#include "ident/batch/batch_summary.h"
#include "ident/batch/manifest.h"
#include "ident/core/input_error.h"
#include "ident/fit/fit_config.h"
#include "ident/report/from_batch.h"
#include "ident/report/html_report.h"

namespace hydroid {
namespace {

struct BatchArgs {
  std::string manifest;
  int jobs = 1;
  bool quiet = false;
  std::string gnuplot = "gnuplot";
  // Heartbeats go out every second; on an oversubscribed or swapping machine a rank may be
  // descheduled for many seconds, and giving a live rank up costs a rerun of its item.
  double rank_timeout = 60.0;
};

int run_batch(const BatchArgs& args) {
  const batch::BatchManifest manifest = batch::read_batch_manifest(args.manifest);
  const fit::FitConfig base = fit::read_fit_config(manifest.configuration);
  std::error_code error;
  std::filesystem::create_directories(manifest.output, error);
  if (error || !std::filesystem::is_directory(manifest.output))
    throw manifest.locator.error("/output", "cannot create the output folder " + manifest.output +
                                                (error ? ": " + error.message() : std::string(": not a folder")));

  batch::BatchRunOptions options;
  options.jobs = args.jobs;
  if (!args.quiet) options.progress = &std::cerr;
  std::vector<batch::ItemOutcome> outcomes;
#ifdef HYDROID_WITH_MPI
  if (launched_with_several_ranks()) {
    // Rank 0 gets the outcomes and writes the summary; the other ranks only ran items.
    std::optional<std::vector<batch::ItemOutcome>> gathered =
        run_items_over_mpi(manifest, base, options, args.rank_timeout);
    if (!gathered) return 0;
    outcomes = std::move(*gathered);
  } else {
    outcomes = batch::run_items(manifest, base, options);
  }
#else
  outcomes = batch::run_items(manifest, base, options);
#endif
  const batch::BatchSummary summary = batch::summarise(manifest, outcomes);
  batch::write_summary(summary, manifest);
  ReportOptions report;
  report.gnuplot = args.gnuplot;
  report.force = true;  // the summary page of the previous run is replaced, as summary.csv is
  write_report(batch_report(summary, manifest), (std::filesystem::path(manifest.output) / "summary").string(), report);

  std::cout << summary.rows.size() << " items: " << summary.done << " run, " << summary.skipped << " up to date, "
            << summary.failed << " failed\n";
  for (const batch::SummaryRow& row : summary.rows)
    if (row.outcome.status == batch::ItemStatus::kFailed)
      std::cout << "failed " << row.item.name << " (exit class " << row.outcome.exit_class << "): " << row.outcome.error
                << "\n";
  for (const batch::SummaryRow& row : summary.rows)
    if (!row.outcome.note.empty()) std::cout << "note on " << row.item.name << ": " << row.outcome.note << "\n";
  for (const std::string& line : batch::drift_lines(summary)) std::cout << "drifting: " << line << "\n";
  const std::filesystem::path out(manifest.output);
  std::cout << "wrote " << (out / "summary.csv").string() << ", " << (out / "summary.json").string() << " and "
            << (out / "summary" / "index.html").string() << "\n";
#ifdef HYDROID_WITH_MPI
  if (summary.exit_code() != 0 && launched_with_several_ranks() && exit_code_hidden_by_launcher())
    std::cerr << "hydroid: the batch exits " << summary.exit_code()
              << ", but mpirun --enable-recovery exits 0 whatever its ranks return; summary.json's \"exit_code\" "
                 "has the batch's\n";
#endif
  return summary.exit_code();
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  app.add_option("MANIFEST", args->manifest, "batch manifest (JSON; docs/batch.md)")->required();
  app.add_option("-j,--jobs", args->jobs, "items run at the same time, each in its own thread (default 1; under mpirun one per rank)")
      ->check(CLI::Range(1, 256));
  app.add_flag("--quiet", args->quiet, "no progress lines on stderr");
  app.add_option("--gnuplot", args->gnuplot, "gnuplot program for the summary page's plots (\"\" = tables only)");
  app.add_option("--rank-timeout", args->rank_timeout,
                 "under mpirun: seconds without a message (heartbeats go out every second) after which a worker "
                 "rank is given up and its item retried on another rank (default 60)")
      ->check(CLI::Range(0.5, 86400.0));
  return [args] { return run_batch(*args); };
}

const bool registered = register_command(
    {"batch", "Run one fit or diagnosis configuration over many recordings (resumable; summary with trends per rig)",
     setup});

}  // namespace
}  // namespace hydroid
