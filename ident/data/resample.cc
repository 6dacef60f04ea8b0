#include "ident/data/resample.h"

#include <algorithm>
#include <cmath>

#include "ident/core/number_text.h"

namespace hydroid {

double median_step(const std::vector<double>& time) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < time.size(); ++i) steps.push_back(time[i] - time[i - 1]);
  if (steps.empty()) return 0.0;
  const std::size_t mid = steps.size() / 2;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(mid), steps.end());
  double median = steps[mid];
  if (steps.size() % 2 == 0) median = (median + *std::max_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(mid))) / 2.0;
  return median;
}

void resample_uniform(Experiment& experiment, double tolerance, const SourceLocation& where,
                      const std::function<SourceLocation(std::size_t)>& locate_row) {
  const std::vector<double>& t = experiment.time;
  const double step = median_step(t);
  double worst = 0.0;
  std::size_t worst_at = 1;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double deviation = std::abs(t[i] - t[i - 1] - step) / step;
    if (deviation > worst) {
      worst = deviation;
      worst_at = i;
    }
  }
  if (worst > tolerance) {
    const SourceLocation row = locate_row(worst_at);
    std::string set_at = format_location(where);  // "file:line:col: "
    while (!set_at.empty() && (set_at.back() == ' ' || set_at.back() == ':')) set_at.pop_back();
    throw InputError(row, "time step from t = " + message_number(t[worst_at - 1]) + " s to t = " + message_number(t[worst_at]) +
                              " s" + (row.line > 0 ? " (line " + std::to_string(row.line) + ")" : std::string()) +
                              " is " + message_number(t[worst_at] - t[worst_at - 1]) + " s, " + message_number(100.0 * worst) +
                              " % off the median step " + message_number(step) + " s; \"resample\" accepts at most " +
                              message_number(100.0 * tolerance) + " % (tolerance set at " + set_at +
                              "). A gap or a clock fault is not jitter: split the file or fix the time column");
  }

  const double start = t.front();
  const auto count = static_cast<std::size_t>(std::floor((t.back() - start) / step * (1.0 + 1e-12))) + 1;
  std::vector<double> grid(count);
  for (std::size_t k = 0; k < count; ++k) grid[k] = start + static_cast<double>(k) * step;
  // For each grid time: the sample at or before it (j) and the weight of sample j + 1.
  std::vector<std::size_t> left(count);
  std::vector<double> weight(count);
  const double snap = 1e-9 * step;  // a grid time within rounding of a sample is that sample
  std::size_t j = 0;
  for (std::size_t k = 0; k < count; ++k) {
    while (j + 1 < t.size() && t[j + 1] <= grid[k] + snap) ++j;
    left[k] = j;
    weight[k] = j + 1 < t.size() ? std::clamp((grid[k] - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0) : 0.0;
  }
  for (Signal& signal : experiment.signals) {
    std::vector<double> values(count);
    for (std::size_t k = 0; k < count; ++k) {
      const double x0 = signal.values[left[k]];
      values[k] = signal.hold == InputHold::zero_order || weight[k] == 0.0
                      ? x0
                      : x0 + weight[k] * (signal.values[left[k] + 1] - x0);
    }
    signal.values = std::move(values);
  }
  ProcessingStep note;
  note.description = "resampled " + std::to_string(t.size()) + " samples onto a uniform grid of " +
                     std::to_string(count) + " samples, step " + message_number(step) + " s (the median; largest step deviation " +
                     message_number(100.0 * worst) + " %, tolerance " + message_number(100.0 * tolerance) +
                     " %); linear signals interpolated, zero_order signals held";
  experiment.time = std::move(grid);
  experiment.sample_period = step;
  experiment.uniform_sampling = true;
  experiment.processing.push_back(std::move(note));
}

}  // namespace hydroid
