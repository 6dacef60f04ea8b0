#include "ident/data/summary.h"

#include <algorithm>
#include <cmath>

#include "ident/data/units.h"

namespace hydroid {
namespace {

/// Runs of >= clip_min_run consecutive samples exactly equal to `extreme`.
ClipFinding runs_at(const std::vector<double>& values, const std::vector<double>& time, double extreme, bool at_max) {
  ClipFinding finding;
  finding.at_max = at_max;
  finding.value = extreme;
  std::size_t i = 0;
  while (i < values.size()) {
    if (values[i] != extreme) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < values.size() && values[end] == extreme) ++end;
    if (end - i >= SummaryRules::clip_min_run) {
      if (finding.runs == 0) finding.first_time = time[i];
      ++finding.runs;
      finding.samples += end - i;
    }
    i = end;
  }
  finding.fraction = values.empty() ? 0.0 : static_cast<double>(finding.samples) / static_cast<double>(values.size());
  return finding;
}

}  // namespace

ExperimentSummary summarize(const Experiment& experiment) {
  ExperimentSummary summary;
  const auto& t = experiment.time;
  summary.samples = t.size();
  summary.uniform = experiment.uniform_sampling;
  if (!t.empty()) {
    summary.t_start = t.front();
    summary.t_end = t.back();
    summary.duration = t.back() - t.front();
  }
  if (t.size() >= 2) {
    std::vector<double> steps(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
    summary.min_step = *std::min_element(steps.begin(), steps.end());
    summary.max_step = *std::max_element(steps.begin(), steps.end());
    summary.mean_step = summary.duration / static_cast<double>(steps.size());
    summary.sample_rate = 1.0 / summary.mean_step;
    std::vector<double> sorted = steps;
    const std::size_t middle = sorted.size() / 2;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(middle), sorted.end());
    summary.median_step = sorted[middle];
    if (sorted.size() % 2 == 0) {
      const double lower = *std::max_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(middle));
      summary.median_step = 0.5 * (summary.median_step + lower);
    }
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (steps[i] > SummaryRules::gap_factor * summary.median_step) {
        summary.gaps.push_back({i + 1, t[i], t[i + 1], steps[i]});
      }
    }
  }

  for (const auto& signal : experiment.signals) {
    SignalSummary s;
    s.name = signal.name;
    s.source_column = signal.source_column;
    s.file_unit = signal.file_unit;
    s.si_unit = signal.si_unit;
    s.noise_std = signal.noise_std;
    s.hold = input_hold_name(signal.hold);
    s.hold_source = signal.hold_source;
    s.derivation = signal.derivation;
    const auto& v = signal.values;
    if (!v.empty()) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      s.min = *lo;
      s.max = *hi;
      // In units of the largest magnitude, so that values near the range of a double (1e308)
      // give a finite mean and std instead of inf; two-pass: no cancellation for signals with a
      // large offset (pressures).
      const double scale = std::max(std::abs(s.min), std::abs(s.max));
      const double unit = scale > 0.0 ? scale : 1.0;
      double sum = 0.0;
      for (double value : v) sum += value / unit;
      const double scaled_mean = sum / static_cast<double>(v.size());
      s.mean = scaled_mean * unit;
      double squares = 0.0;
      for (double value : v) squares += (value / unit - scaled_mean) * (value / unit - scaled_mean);
      s.std = std::sqrt(squares / static_cast<double>(v.size())) * unit;
      s.constant = s.min == s.max;
      if (const StandardSignal* standard = find_standard_signal(s.name); standard && standard->bounded) {
        s.range_lower = standard->lower;
        s.range_upper = standard->upper;
        s.outside_range = s.min < standard->lower || s.max > standard->upper;
      }
      if (!s.constant) {
        for (const bool at_max : {false, true}) {
          ClipFinding finding = runs_at(v, t, at_max ? s.max : s.min, at_max);
          if (finding.samples >= SummaryRules::clip_min_run && finding.fraction >= SummaryRules::clip_min_fraction) {
            s.clipping.push_back(finding);
          }
        }
      }
    }
    summary.signals.push_back(std::move(s));
  }
  return summary;
}

}  // namespace hydroid
