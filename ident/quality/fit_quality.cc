#include "ident/quality/fit_quality.h"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace hydroid::quality {
namespace {

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (const double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

}  // namespace

std::vector<double> autocorrelation(const std::vector<double>& x, int max_lag) {
  const std::size_t n = x.size();
  const double m = mean(x);
  double c0 = 0.0;
  for (const double v : x) c0 += (v - m) * (v - m);
  std::vector<double> r(static_cast<std::size_t>(max_lag) + 1, 0.0);
  if (c0 <= 0.0) return r;
  for (int k = 0; k <= max_lag; ++k) {
    double c = 0.0;
    for (std::size_t t = 0; t + static_cast<std::size_t>(k) < n; ++t) c += (x[t] - m) * (x[t + k] - m);
    r[k] = c / c0;
  }
  return r;
}

std::vector<double> cross_correlation(const std::vector<double>& x, const std::vector<double>& y, int max_lag) {
  assert(x.size() == y.size());
  const long n = static_cast<long>(x.size());
  const double mx = mean(x), my = mean(y);
  double sx = 0.0, sy = 0.0;
  for (long t = 0; t < n; ++t) {
    sx += (x[t] - mx) * (x[t] - mx);
    sy += (y[t] - my) * (y[t] - my);
  }
  std::vector<double> r(2 * static_cast<std::size_t>(max_lag) + 1, 0.0);
  if (sx <= 0.0 || sy <= 0.0) return r;
  const double norm = std::sqrt(sx * sy);
  for (int k = -max_lag; k <= max_lag; ++k) {
    double c = 0.0;
    for (long t = std::max(0L, static_cast<long>(k)); t < n && t - k < n; ++t) c += (x[t] - mx) * (y[t - k] - my);
    r[k + max_lag] = c / norm;
  }
  return r;
}

SignalQuality compute_signal_quality(const std::vector<double>& measured, const std::vector<double>& predicted,
                                     const std::vector<double>& input, const QualityOptions& options) {
  assert(measured.size() == predicted.size() && measured.size() >= 2);
  SignalQuality q;
  const std::size_t n = measured.size();
  q.samples = n;
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = measured[i] - predicted[i];
  const ErrorMetrics m = error_metrics(measured, e, options.noise_sigma);
  q.rmse = m.rmse;
  q.nrmse = m.nrmse;
  q.without_variance = m.without_variance;
  q.fit_percent = m.fit_percent;
  q.r_squared = m.r_squared;
  q.max_abs_error = m.max_abs_error;

  const int lags = std::min<int>(options.max_lag, static_cast<int>(n) - 1);
  q.band = options.band_z / std::sqrt(static_cast<double>(n));
  const std::vector<double> r = autocorrelation(e, lags);
  for (int k = 1; k <= lags; ++k) {
    q.max_autocorrelation = std::max(q.max_autocorrelation, std::abs(r[k]));
    if (std::abs(r[k]) > q.band) ++q.autocorrelation_outside;
  }
  q.white = q.autocorrelation_outside <= options.allowed_excursions;

  if (input.size() == n) {
    const std::vector<double> c = cross_correlation(e, input, lags);
    for (const double v : c) {
      q.max_cross_correlation = std::max(q.max_cross_correlation, std::abs(v));
      if (std::abs(v) > q.band) ++q.cross_correlation_outside;
    }
    q.independent = q.cross_correlation_outside <= options.allowed_excursions;
  }
  return q;
}

void add_relative_error(SignalQuality* q, const std::vector<double>& measured, const std::vector<double>& predicted,
                        const std::vector<double>& reference, const std::string& reference_name) {
  assert(measured.size() == predicted.size() && measured.size() == reference.size());
  double error = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    error += (measured[i] - predicted[i]) * (measured[i] - predicted[i]);
    norm += reference[i] * reference[i];
  }
  q->relative_error_reference = reference_name;
  q->relative_error = norm > 0.0 ? std::sqrt(error / norm) : std::nan("");
}

std::string format_quality_table(const std::vector<SignalQuality>& rows, const std::string& title) {
  std::string out = title + "\n";
  out += fmt::format("  {:<28} {:<16} {:>7} {:>8} {:>8} {:>8} {:>11} {:>11}  {:<14} {:<14}\n", "experiment", "signal",
                     "N", "fit %", "R^2", "NRMSE", "RMSE", "max |e|", "whiteness", "vs input");
  for (const auto& q : rows) {
    std::string exp = q.experiment;
    if (exp.size() > 28) exp = "..." + exp.substr(exp.size() - 25);
    const std::string white = fmt::format("{} {}/25", q.white ? "ok" : "NO", q.autocorrelation_outside);
    const std::string indep =
        q.input.empty() ? std::string("-")
                        : fmt::format("{} {} {}", q.independent ? "ok" : "NO", q.input, q.cross_correlation_outside);
    out += fmt::format("  {:<28} {:<16} {:>7} {:>8.2f} {:>8.4f} {:>8.4f} {:>11.4g} {:>11.4g}  {:<14} {:<14}\n", exp,
                       q.signal + (q.unit.empty() ? "" : " [" + q.unit + "]"), q.samples, q.fit_percent, q.r_squared,
                       q.nrmse, q.rmse, q.max_abs_error, white, indep);
  }
  for (const auto& q : rows)
    if (q.without_variance)
      out += fmt::format("  {} in {}: no variance beyond its noise (std <= {:g} sigma): fit % and R^2 not meaningful\n",
                         q.signal, q.experiment, kNoVarianceFactor);
  for (const auto& q : rows)
    if (!q.relative_error_reference.empty())
      out += fmt::format("  relative error ||tau - tau_hat|| / ||tau|| (tau = {}) of {} in {}: {:.3f} %\n",
                         q.relative_error_reference, q.signal, q.experiment, 100.0 * q.relative_error);
  return out;
}

nlohmann::json to_json(const SignalQuality& q) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["experiment"] = q.experiment;
  j["signal"] = q.signal;
  j["unit"] = q.unit;
  j["samples"] = q.samples;
  j["rmse"] = num(q.rmse);
  j["nrmse"] = num(q.nrmse);
  j["fit_percent"] = num(q.fit_percent);
  if (q.without_variance) j["without_variance"] = true;
  j["r_squared"] = num(q.r_squared);
  j["max_abs_error"] = num(q.max_abs_error);
  j["whiteness"] = {{"lags", 25}, {"band", q.band}, {"max_abs_autocorrelation", num(q.max_autocorrelation)},
                    {"lags_outside_band", q.autocorrelation_outside}, {"white", q.white}};
  if (!q.input.empty())
    j["input_correlation"] = {{"input", q.input},
                              {"max_abs_cross_correlation", num(q.max_cross_correlation)},
                              {"lags_outside_band", q.cross_correlation_outside},
                              {"independent", q.independent}};
  if (!q.relative_error_reference.empty())
    j["relative_error"] = {{"reference", q.relative_error_reference}, {"value", num(q.relative_error)}};
  return j;
}

}  // namespace hydroid::quality
