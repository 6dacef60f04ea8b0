#pragma once
// Helpers that fill a ReportData from plain vectors, for commands that have residuals and inputs but
// no ready-made correlation plots.

#include <string>
#include <utility>
#include <vector>

#include "ident/report/report_data.h"

namespace hydroid {

/// A named input signal for cross-correlation (values on the residual's time base).
struct NamedSeries {
  std::string name;
  std::vector<double> values;
};

/// Appends to `report.correlations` the residual's normalised autocorrelation at lags 0..max_lag and
/// its cross-correlation with each input at lags -max_lag..max_lag (quality::autocorrelation and
/// quality::cross_correlation, ident/quality/fit_quality.h: positive lag = residual after the input),
/// with the 99 % band ±2.576/sqrt(N). Non-finite residual or input samples count as 0 (the mean of a
/// white residual), which biases |r| low by the fraction of such samples. Throws InputError if an input's length differs from the residual's.
void add_residual_correlations(ReportData& report, const std::string& experiment,
                               const std::string& signal, const std::vector<double>& residual,
                               const std::vector<NamedSeries>& inputs, double sample_period,
                               int max_lag = 25);

/// Appends `comparison` to report.time_series and its residual (measured - simulated) correlations
/// as add_residual_correlations does; the sample period is the mean step of comparison.t.
void add_comparison(ReportData& report, TimeSeriesComparison comparison,
                    const std::vector<NamedSeries>& inputs, int max_lag = 25);

/// Residual measured - simulated of a comparison (NaN where either is not finite).
std::vector<double> residual_of(const TimeSeriesComparison& comparison);

}  // namespace hydroid
