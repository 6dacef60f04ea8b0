#pragma once
// Statistics and findings of one experiment, as `hydroid inspect` prints them: per-signal
// min/max/mean/std, sampling, and three findings that usually mean the recording needs care:
//  - gaps:     a time step larger than 1.5 x the median step;
//  - clipping: a signal sitting at its exact minimum or maximum for runs of >= 3 consecutive samples
//              that together make >= 0.5 % of the samples (sensor or amplifier saturation);
//  - constant: a signal with min == max (carries no information for a fit);
//  - range:    a standard signal with a contract range (u, x in [-1, 1]) that leaves it.

#include <cstddef>
#include <string>
#include <vector>

#include "ident/data/experiment.h"

namespace hydroid {

/// Thresholds of the findings (documented above; exposed so tests and docs quote one place).
struct SummaryRules {
  static constexpr double gap_factor = 1.5;              ///< step > gap_factor x median step is a gap
  static constexpr std::size_t clip_min_run = 3;         ///< consecutive samples at the extreme
  static constexpr double clip_min_fraction = 0.005;     ///< of all samples, in such runs
};

struct ClipFinding {
  bool at_max = false;           ///< true: at the maximum; false: at the minimum
  double value = 0.0;            ///< the extreme [SI]
  std::size_t samples = 0;       ///< samples in runs of >= clip_min_run at the extreme
  std::size_t runs = 0;          ///< number of such runs
  double fraction = 0.0;         ///< samples / size()
  double first_time = 0.0;       ///< start of the first such run [s]
};

struct SignalSummary {
  std::string name;
  std::string source_column;
  std::string file_unit;   ///< "" = none given
  std::string si_unit;     ///< "" = unknown
  double noise_std = 0.0;  ///< from the sidecar's "noise" (propagated for derived signals), SI; 0 = not stated
  std::string hold;         ///< "zero_order" | "linear"
  std::string hold_source;  ///< why (Signal::hold_source)
  std::string derivation;   ///< how a derived signal was made; "" = recorded
  double min = 0.0, max = 0.0, mean = 0.0;
  double std = 0.0;        ///< population standard deviation (divides by N)
  bool constant = false;   ///< min == max
  std::vector<ClipFinding> clipping;  ///< at most two: minimum, maximum
  bool outside_range = false;  ///< a bounded standard signal (u, x) leaves [range_lower, range_upper]
  double range_lower = 0.0, range_upper = 0.0;
};

struct Gap {
  std::size_t index = 0;   ///< 0-based sample index after the gap
  double t_before = 0.0;   ///< [s]
  double t_after = 0.0;    ///< [s]
  double step = 0.0;       ///< t_after - t_before [s]
};

struct ExperimentSummary {
  std::size_t samples = 0;
  double t_start = 0.0, t_end = 0.0, duration = 0.0;  ///< [s]
  bool uniform = false;
  double mean_step = 0.0, median_step = 0.0, min_step = 0.0, max_step = 0.0;  ///< [s]
  double sample_rate = 0.0;  ///< 1 / mean_step [Hz]
  std::vector<Gap> gaps;
  std::vector<SignalSummary> signals;
};

ExperimentSummary summarize(const Experiment& experiment);

}  // namespace hydroid
