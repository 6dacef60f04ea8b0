// hydroid frf DATA --in u --out y [--ref r] [-o frf.csv] [--segment N] [--overlap 0.5]
//             [--window hann|rect] [--periodic PERIOD_SAMPLES] [--skip-periods 1]
//             [--map COLUMN=NAME ...] [--unit COLUMN=UNIT ...] [--force]
// Estimates the frequency response out/in of a uniformly sampled dataset (Welch H1 with coherence
// and Bendat-Piersol error; periodic mode for multisines/periodic noise; with --ref, P_r,out/P_r,in
// for an input that is itself noisy). Writes the FRF CSV of ident/frequency/frf_io.h to -o, or to
// standard output. Bad input (missing signal, non-uniform sampling, record too short) exits 2.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "apps/column_flags.h"
#include "apps/command_registry.h"
#include "ident/core/input_error.h"
#include "ident/data/experiment.h"
#include "ident/frequency/frf.h"
#include "ident/frequency/frf_io.h"
#include "ident/io/output_file.h"

namespace hydroid {
namespace {

struct FrfArgs {
  std::string data;
  std::string input;
  std::string output;
  std::string reference;
  std::string out_file;
  std::size_t segment = 0;
  double overlap = 0.5;
  std::string window = "hann";
  std::size_t period = 0;
  std::size_t skip_periods = 1;
  bool force = false;
  ColumnFlags columns;  ///< --map, --unit: as inspect, simulate
};

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

int run(const FrfArgs& a) {
  if (!a.out_file.empty()) check_may_write(a.out_file, a.force);
  const Experiment e = load_experiment(a.data, a.columns.load_options());
  frequency::FrfOptions o;
  o.segment_length = a.segment;
  o.overlap = a.overlap;
  o.window = a.window == "rect" ? frequency::Window::rectangular : frequency::Window::hann;
  o.period_samples = a.period;
  o.skip_periods = a.skip_periods;
  const std::string invalid = o.Validate();
  if (!invalid.empty()) throw InputError("frf options: " + invalid);

  frequency::FrfEstimate est;
  if (a.reference.empty()) {
    est = frequency::estimate_frf(e, a.input, a.output, o);
  } else {
    e.require_uniform_sampling("frequency response (FFT needs uniform sampling)");
    est = frequency::estimate_frf_with_reference(e.require_any_unit(a.reference, "frf --ref"),
                                                 e.require_any_unit(a.input, "frf --in"),
                                                 e.require_any_unit(a.output, "frf --out"), e.sample_period, o);
  }
  if (!est.ok) throw InputError(SourceLocation{a.data, 0, 0}, "cannot estimate the frequency response: " + est.reason);

  std::string comment = "hydroid frf: " + a.output + " over " + a.input;
  if (!a.reference.empty()) comment += " (reference " + a.reference + ")";
  comment += " from " + a.data + (e.sha256.empty() ? "" : " sha256 " + e.sha256) + "; " +
             (est.periodic ? "periodic, period " : std::string("window ") + frequency::window_name(est.window) +
                                                       ", segment ") +
             std::to_string(est.segment_length) + " samples, " + std::to_string(est.segments) +
             (est.periodic ? " periods" : " segments") + ", effective averages " + num(est.frf.averages) +
             ", sample period " + num(est.sample_period) + " s";
  if (!est.periodic) comment += "; " + est.choice.describe(est.segments, est.overlap, est.frf.averages);
  if (a.out_file.empty()) {
    std::cout << frequency::format_frf_csv(est.frf, comment);
  } else {
    frequency::write_frf_csv(a.out_file, est.frf, comment, a.force);
    std::size_t coherent = 0;
    for (double g2 : est.frf.coherence) coherent += g2 > 0.9 ? 1 : 0;
    std::cout << "wrote " << a.out_file << ": " << est.frf.size() << " lines, " << num(est.frf.frequency.front())
              << " .. " << num(est.frf.frequency.back()) << " Hz, " << coherent << " with coherence > 0.9\n";
  }
  return 0;
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<FrfArgs>();
  app.add_option("DATA", args->data, "data file (.csv with optional NAME.json sidecar, or .mat)")->required();
  app.add_option("--in", args->input, "input signal name, e.g. u")->required();
  app.add_option("--out", args->output, "output signal name, e.g. y or x")->required();
  app.add_option("--ref", args->reference,
                 "reference signal (e.g. u) for an input that is itself noisy: H = P_ref,out / P_ref,in");
  app.add_option("-o,--output", args->out_file, "FRF CSV to write (default: standard output)");
  app.add_option("--segment", args->segment,
                 "samples per segment (default: largest power of two giving >= 8 averages)")
      ->check(CLI::Range(std::size_t(16), std::size_t(1) << 30));
  app.add_option("--overlap", args->overlap, "segment overlap fraction (default 0.5)")->check(CLI::Range(0.0, 0.95));
  app.add_option("--window", args->window, "segment window: hann (default) or rect")
      ->check(CLI::IsMember({"hann", "rect"}));
  app.add_option("--periodic", args->period,
                 "periodic excitation with this period in samples: synchronous averaging, rectangular window")
      ->check(CLI::Range(std::size_t(16), std::size_t(1) << 30));
  app.add_option("--skip-periods", args->skip_periods, "periodic mode: leading periods dropped (default 1)");
  args->columns.add_to(app);
  app.add_flag("--force", args->force, "overwrite an existing output file");
  return [args]() { return run(*args); };
}

const bool registered =
    register_command({"frf", "Estimate a frequency response (H1, coherence, error bounds) from a dataset", setup});

}  // namespace
}  // namespace hydroid
