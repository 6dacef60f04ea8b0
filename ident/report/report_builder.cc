#include "ident/report/report_builder.h"

#include <cmath>

#include "ident/core/input_error.h"
#include "ident/quality/fit_quality.h"

namespace hydroid {
namespace {

// Correlations need finite samples: non-finite residual samples are replaced by 0 (the mean of a
// white residual), which biases the estimate towards 0 by the fraction of such samples.
std::vector<double> finite_or_zero(const std::vector<double>& x) {
  std::vector<double> out(x);
  for (double& v : out) {
    if (!std::isfinite(v)) v = 0.0;
  }
  return out;
}

}  // namespace

const char* to_string(ReportKind kind) {
  switch (kind) {
    case ReportKind::kFit: return "fit";
    case ReportKind::kDiagnosis: return "diagnosis";
    case ReportKind::kFrequency: return "frequency";
    case ReportKind::kBatch: return "batch";
  }
  return "fit";
}

const char* to_string(ExperimentRole role) {
  return role == ExperimentRole::kValidation ? "validation" : "estimation";
}

double correlation_band(const CorrelationPlot& plot) {
  return plot.samples == 0 ? 0.0 : plot.band_z / std::sqrt(static_cast<double>(plot.samples));
}

void add_residual_correlations(ReportData& report, const std::string& experiment,
                               const std::string& signal, const std::vector<double>& residual,
                               const std::vector<NamedSeries>& inputs, double sample_period,
                               int max_lag) {
  if (max_lag < 0) throw InputError("correlation plots: max_lag must be >= 0, got " + std::to_string(max_lag));
  const std::vector<double> e = finite_or_zero(residual);
  CorrelationPlot auto_plot;
  auto_plot.experiment = experiment;
  auto_plot.signal = signal;
  auto_plot.samples = e.size();
  auto_plot.sample_period = sample_period;
  auto_plot.values = quality::autocorrelation(e, max_lag);
  for (int k = 0; k <= max_lag; ++k) auto_plot.lags.push_back(k);
  report.correlations.push_back(std::move(auto_plot));

  for (const NamedSeries& input : inputs) {
    if (input.values.size() != residual.size()) {
      throw InputError("correlation plots: input '" + input.name + "' has " +
                       std::to_string(input.values.size()) + " samples but the residual of '" + signal +
                       "' in '" + experiment + "' has " + std::to_string(residual.size()));
    }
    CorrelationPlot cross;
    cross.experiment = experiment;
    cross.signal = signal;
    cross.input = input.name;
    cross.samples = e.size();
    cross.sample_period = sample_period;
    cross.values = quality::cross_correlation(e, finite_or_zero(input.values), max_lag);
    for (int k = -max_lag; k <= max_lag; ++k) cross.lags.push_back(k);
    report.correlations.push_back(std::move(cross));
  }
}

std::vector<double> residual_of(const TimeSeriesComparison& comparison) {
  const std::size_t n = std::min(comparison.measured.size(), comparison.simulated.size());
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double m = comparison.measured[i], s = comparison.simulated[i];
    r[i] = (std::isfinite(m) && std::isfinite(s)) ? m - s : std::nan("");
  }
  return r;
}

void add_comparison(ReportData& report, TimeSeriesComparison comparison,
                    const std::vector<NamedSeries>& inputs, int max_lag) {
  const std::vector<double>& t = comparison.t;
  const double period = t.size() >= 2 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 0.0;
  add_residual_correlations(report, comparison.experiment, comparison.signal, residual_of(comparison),
                            inputs, period, max_lag);
  report.time_series.push_back(std::move(comparison));
}

}  // namespace hydroid
