// Residual diagnostics (diagnostics.h).

#include "ident/diagnosis/diagnostics.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "ident/quality/fit_quality.h"

namespace hydroid::diagnosis {

namespace {

double max_abs(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x)
    if (std::isfinite(v)) m = std::max(m, std::abs(v));
  return m;
}

double mean_of(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

/// Plot material: the scatter and a 30-bin mean.
void attach_plot(Finding* f, const std::vector<double>& x, const std::vector<double>& y, const std::string& label,
                 const std::string& unit) {
  f->x = x;
  f->y = y;
  f->x_label = label;
  f->x_unit = unit;
  binned_mean(x, y, 30, &f->binned_x, &f->binned_y);
}

}  // namespace

double effective_sample_factor(const std::vector<double>& x, int max_lag) {
  if (x.size() < 8) return 1.0;
  const int lags = std::min<int>(max_lag, static_cast<int>(x.size() / 4));
  const std::vector<double> r = quality::autocorrelation(x, lags);
  double s = 1.0;
  for (int k = 1; k <= lags; ++k) {
    if (r[static_cast<std::size_t>(k)] < 0.05) break;
    s += 2.0 * r[static_cast<std::size_t>(k)];
  }
  return std::sqrt(std::max(1.0, s));
}

Regression least_squares(const std::vector<std::vector<double>>& columns, const std::vector<double>& y) {
  Regression out;
  const Eigen::Index n = static_cast<Eigen::Index>(y.size());
  const Eigen::Index p = static_cast<Eigen::Index>(columns.size());
  if (p == 0 || n <= p + 2) return out;
  Eigen::MatrixXd X(n, p);
  Eigen::VectorXd Y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Y(k) = std::isfinite(y[static_cast<std::size_t>(k)]) ? y[static_cast<std::size_t>(k)] : 0.0;
    for (Eigen::Index j = 0; j < p; ++j) {
      const double v = columns[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
      X(k, j) = std::isfinite(v) ? v : 0.0;
    }
  }
  // Column scaling for conditioning.
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double s = X.col(j).norm();
    scale(j) = s > 0.0 ? s : 1.0;
    X.col(j) /= scale(j);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < p) return out;
  const Eigen::VectorXd c = qr.solve(Y);
  const Eigen::VectorXd e = Y - X * c;
  const double s2 = e.squaredNorm() / static_cast<double>(n - p);
  const Eigen::MatrixXd XtXi = (X.transpose() * X).inverse();
  std::vector<double> ev(e.data(), e.data() + n);
  out.correction = effective_sample_factor(ev);
  const double ybar = Y.mean();
  const double sst = (Y.array() - ybar).square().sum();
  out.r_squared = sst > 0.0 ? 1.0 - e.squaredNorm() / sst : 0.0;
  out.residual_std = std::sqrt(s2);
  for (Eigen::Index j = 0; j < p; ++j) {
    out.coefficients.push_back(c(j) / scale(j));
    const double se = std::sqrt(std::max(0.0, s2 * XtXi(j, j)));
    out.t.push_back(se > 0.0 ? c(j) / se / out.correction : 0.0);
  }
  out.ok = true;
  return out;
}

void binned_mean(const std::vector<double>& x, const std::vector<double>& y, int bins, std::vector<double>* bx,
                 std::vector<double>* by) {
  bx->clear();
  by->clear();
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k)
    if (std::isfinite(x[k]) && std::isfinite(y[k])) order.push_back(k);
  if (order.size() < static_cast<std::size_t>(2 * bins) || bins < 1) return;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  for (int b = 0; b < bins; ++b) {
    const std::size_t lo = order.size() * static_cast<std::size_t>(b) / static_cast<std::size_t>(bins);
    const std::size_t hi = order.size() * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(bins);
    double sx = 0.0, sy = 0.0;
    for (std::size_t k = lo; k < hi; ++k) {
      sx += x[order[k]];
      sy += y[order[k]];
    }
    const double n = static_cast<double>(hi - lo);
    bx->push_back(sx / n);
    by->push_back(sy / n);
  }
}

std::vector<double> derivative(const std::vector<double>& t, const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2 || t.size() != n) return d;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : n - 1;
    d[k] = (x[b] - x[a]) / (t[b] - t[a]);
  }
  return d;
}

Finding velocity_regression(const std::string& signal, const std::vector<double>& residual, double sigma,
                            const std::vector<double>& velocity) {
  Finding f;
  f.name = signal + " error vs velocity (sign, low-speed peak, slope)";
  f.signal = signal;
  f.score_name = "max |t| of the sign / Stribeck / slope terms";
  const double vmax = max_abs(velocity);
  if (!(vmax > 0.0)) {
    f.text = "no motion: velocity regression not possible";
    return f;
  }
  const double w = 0.02 * vmax;
  std::vector<double> one(residual.size(), 1.0), sgn(residual.size());
  for (std::size_t k = 0; k < residual.size(); ++k) sgn[k] = velocity[k] / std::sqrt(velocity[k] * velocity[k] + w * w);
  Regression best;
  double best_vs = 0.0;
  for (double share : {0.03, 0.06, 0.12, 0.25}) {
    const double vs = share * vmax;
    std::vector<double> bump(residual.size());
    for (std::size_t k = 0; k < residual.size(); ++k) bump[k] = std::exp(-std::pow(velocity[k] / vs, 2)) * sgn[k];
    Regression r = least_squares({one, sgn, bump, velocity}, residual);
    if (r.ok && (!best.ok || r.residual_std < best.residual_std)) {
      best = r;
      best_vs = vs;
    }
  }
  if (!best.ok) {
    f.text = "velocity regression is rank-deficient";
    return f;
  }
  const double t_sign = std::abs(best.t[1]), t_bump = std::abs(best.t[2]), t_slope = std::abs(best.t[3]);
  f.score = std::max({t_sign, t_bump, t_slope});
  f.points_to = {{Effect::coulomb_friction, t_sign}, {Effect::stribeck_friction, t_bump}, {Effect::viscous_friction, t_slope}};
  const double step = 2.0 * best.coefficients[1];
  f.numbers = {{"step_at_zero_velocity", step},        {"step_over_sigma", sigma > 0 ? step / sigma : 0.0},
               {"t_sign", best.t[1]},                  {"stribeck_peak", best.coefficients[2]},
               {"t_stribeck", best.t[2]},              {"stribeck_velocity", best_vs},
               {"slope", best.coefficients[3]},        {"t_slope", best.t[3]},
               {"effective_sample_factor", best.correction}};
  const char* which = t_sign >= t_bump && t_sign >= t_slope ? "tracks sign(v)"
                      : t_bump >= t_slope                   ? "peaks at low speed"
                                                            : "grows with v";
  f.text = fmt::format("{} error {} (step {:+.3g} at v = 0 = {:.1f} sigma; t: sign {:.1f}, low-speed {:.1f}, slope {:.1f})",
                       signal, which, step, sigma > 0 ? step / sigma : 0.0, best.t[1], best.t[2], best.t[3]);
  attach_plot(&f, velocity, residual, "velocity v", "m/s");
  return f;
}

Finding lag_regression(const std::string& signal, const std::vector<double>& time, const std::vector<double>& residual,
                       double sigma, const std::vector<double>& simulated, const std::vector<double>& command) {
  Finding f;
  f.name = signal + " error vs rate of the simulated signal (delay)";
  f.signal = signal;
  f.score_name = "|t| of the rate term";
  const std::vector<double> rate = derivative(time, simulated);
  const std::vector<double> one(residual.size(), 1.0);
  const Regression r = least_squares({one, rate}, residual);
  if (!r.ok) {
    f.text = "simulated signal constant: no lag regression";
    return f;
  }
  const double delay = -r.coefficients[1];
  f.score = std::abs(r.t[1]);
  // Positive apparent delay points to a missing transport delay (or spool slew); negative to a
  // model that is too slow (compliance, losses) -- a share only.
  if (delay > 0.0) {
    f.points_to = {{Effect::transport_delay, f.score}, {Effect::slew_rate_limit, 0.5 * f.score}};
    f.starts["valve.delay"] = delay;
  } else {
    f.points_to = {{Effect::hose_compliance, 0.3 * f.score}, {Effect::pressure_losses, 0.3 * f.score}};
  }
  int peak_lag = 0;
  double peak = 0.0;
  const double dt = time.size() > 1 ? (time.back() - time.front()) / static_cast<double>(time.size() - 1) : 0.0;
  if (!command.empty() && command.size() == residual.size()) {
    const int lags = std::min<int>(static_cast<int>(residual.size() / 4), dt > 0 ? static_cast<int>(0.1 / dt) + 1 : 25);
    const std::vector<double> cc = quality::cross_correlation(residual, command, lags);
    for (int k = -lags; k <= lags; ++k)
      if (std::abs(cc[static_cast<std::size_t>(k + lags)]) > std::abs(peak)) {
        peak = cc[static_cast<std::size_t>(k + lags)];
        peak_lag = k;
      }
  }
  f.numbers = {{"apparent_delay", delay},         {"t_rate", r.t[1]},
               {"r_squared", r.r_squared},        {"command_error_peak_lag", peak_lag * dt},
               {"command_error_peak", peak},      {"effective_sample_factor", r.correction}};
  f.text = fmt::format("{} error ~ -D d{}/dt with D = {:.3g} ms (t = {:.1f}, R^2 = {:.2f}); command-error "
                       "cross-correlation peaks at {:+.3g} ms",
                       signal, signal, 1e3 * delay, r.t[1], r.r_squared, 1e3 * peak_lag * dt);
  (void)sigma;
  attach_plot(&f, rate, residual, "d" + signal + "/dt (simulated)", "");
  return f;
}

Finding regress_on(const std::string& name, const std::string& signal, const std::vector<double>& residual,
                   double sigma, const std::vector<double>& regressor, const std::string& regressor_label,
                   const std::string& regressor_unit, const std::map<Effect, double>& points_to) {
  Finding f;
  f.name = name;
  f.signal = signal;
  f.score_name = "|t| of the slope";
  const std::vector<double> one(residual.size(), 1.0);
  const Regression r = least_squares({one, regressor}, residual);
  if (!r.ok) {
    f.text = regressor_label + " constant: no regression";
    return f;
  }
  f.score = std::abs(r.t[1]);
  for (const auto& [e, share] : points_to) f.points_to[e] = share * f.score;
  f.numbers = {{"slope", r.coefficients[1]}, {"t", r.t[1]}, {"r_squared", r.r_squared},
               {"effective_sample_factor", r.correction}};
  const double span = max_abs(regressor);
  f.text = fmt::format("{} error {} with {} (slope x range = {:+.3g} = {:.1f} sigma; t = {:.1f})", signal,
                       f.score > 3.0 ? "changes" : "hardly changes", regressor_label, r.coefficients[1] * span,
                       sigma > 0 ? r.coefficients[1] * span / sigma : 0.0, r.t[1]);
  attach_plot(&f, regressor, residual, regressor_label, regressor_unit);
  return f;
}

Finding null_band(const std::string& signal, const std::vector<double>& residual, double sigma,
                  const std::vector<double>& spool, double band) {
  Finding f;
  f.name = signal + " error near spool null";
  f.signal = signal;
  f.score_name = "t of the mean-square difference inside/outside the null band";
  std::vector<double> in, out;
  const double s2 = sigma > 0 ? sigma * sigma : 1.0;
  for (std::size_t k = 0; k < residual.size(); ++k) (std::abs(spool[k]) < band ? in : out).push_back(residual[k] * residual[k] / s2);
  if (in.size() < 10 || out.size() < 10) {
    f.text = "too few samples inside or outside the null band";
    return f;
  }
  auto var = [](const std::vector<double>& x, double m) {
    double s = 0.0;
    for (double v : x) s += (v - m) * (v - m);
    return s / static_cast<double>(x.size() - 1);
  };
  const double mi = mean_of(in), mo = mean_of(out);
  std::vector<double> centred;
  for (std::size_t k = 0; k < residual.size(); ++k) centred.push_back(residual[k]);
  const double factor = effective_sample_factor(centred);
  const double se = std::sqrt(var(in, mi) / in.size() + var(out, mo) / out.size());
  const double t = se > 0 ? (mi - mo) / se / factor : 0.0;
  f.score = std::max(0.0, t);
  f.points_to = {{Effect::valve_overlap, f.score}, {Effect::valve_null_leakage, f.score}};
  f.numbers = {{"band", band}, {"mean_square_inside", mi}, {"mean_square_outside", mo}, {"t", t},
               {"samples_inside", in.size()}};
  f.text = fmt::format("{} error near spool null (|x| < {:.3g}): mean square {:.3g} sigma^2 against {:.3g} elsewhere (t = {:.1f})",
                       signal, band, mi, mo, t);
  std::vector<double> sq;
  for (double v : residual) sq.push_back(v);
  attach_plot(&f, spool, sq, "spool position x", "1");
  return f;
}

Finding hold_drift(const std::string& signal, const std::vector<double>& time, const std::vector<double>& residual,
                   double sigma, const std::vector<double>& command, double min_hold) {
  Finding f;
  f.name = signal + " error drift in hold phases";
  f.signal = signal;
  f.score_name = "rms t of the error slope over hold phases";
  if (command.size() != residual.size() || time.size() != residual.size() || residual.size() < 10) {
    f.text = "no command: hold phases unknown";
    return f;
  }
  const double umax = max_abs(command);
  const std::vector<double> du = derivative(time, command);
  const double dumax = max_abs(du);
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::size_t start = 0;
  bool in = false;
  for (std::size_t k = 0; k <= residual.size(); ++k) {
    const bool hold = k < residual.size() && std::abs(du[k]) <= 1e-3 * dumax + 1e-12 && std::abs(command[k]) <= 0.05 * umax;
    if (hold && !in) {
      start = k;
      in = true;
    } else if (!hold && in) {
      in = false;
      if (time[k - 1] - time[start] >= min_hold) runs.push_back({start, k});
    }
  }
  if (runs.empty()) {
    f.text = "no hold phases (command at rest near 0 for >= " + fmt::format("{:.3g}", min_hold) + " s)";
    return f;
  }
  double sum_t2 = 0.0, max_slope = 0.0;
  for (const auto& [a, b] : runs) {
    std::vector<double> one, tt, ee;
    for (std::size_t k = a; k < b; ++k) {
      one.push_back(1.0);
      tt.push_back(time[k] - time[a]);
      ee.push_back(residual[k]);
    }
    const Regression r = least_squares({one, tt}, ee);
    if (!r.ok) continue;
    sum_t2 += r.t[1] * r.t[1];
    if (std::abs(r.coefficients[1]) > std::abs(max_slope)) max_slope = r.coefficients[1];
  }
  f.score = std::sqrt(sum_t2 / static_cast<double>(runs.size()));
  f.points_to = {{Effect::internal_leakage, f.score}, {Effect::valve_null_leakage, f.score}};
  f.numbers = {{"hold_phases", runs.size()}, {"largest_slope", max_slope}, {"rms_t", f.score}};
  f.text = fmt::format("{} error drifts in {} hold phase(s): up to {:+.3g} per s ({:.1f} sigma/s; rms t = {:.1f})", signal,
                       runs.size(), max_slope, sigma > 0 ? max_slope / sigma : 0.0, f.score);
  return f;
}

Finding spectral_peak(const std::string& signal, const std::vector<double>& time, const std::vector<double>& residual,
                      double sigma) {
  Finding f;
  f.name = signal + " error spectrum (resonance)";
  f.signal = signal;
  f.score_name = "peak / median of the bins in [f/2, 2f], minus the white-noise expectation";
  f.connect = true;
  const std::size_t n = residual.size();
  const std::size_t len = std::min<std::size_t>(1024, n / 4);
  if (len < 32 || time.size() != n) {
    f.text = "record too short for a spectrum";
    return f;
  }
  const double dt = (time.back() - time.front()) / static_cast<double>(n - 1);
  const std::size_t hop = len / 2;
  const std::size_t bins = len / 2;
  std::vector<double> psd(bins, 0.0);
  int segments = 0;
  const double m = mean_of(residual);
  for (std::size_t s0 = 0; s0 + len <= n; s0 += hop, ++segments) {
    for (std::size_t b = 1; b < bins; ++b) {
      std::complex<double> acc = 0.0;
      for (std::size_t k = 0; k < len; ++k) {
        const double w = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(k) / static_cast<double>(len));
        acc += w * (residual[s0 + k] - m) * std::polar(1.0, -2.0 * M_PI * static_cast<double>(b * k) / static_cast<double>(len));
      }
      psd[b] += std::norm(acc);
    }
  }
  double best = 0.0, best_f = 0.0;
  // Skip the lowest bins (slow drifts of any model error) and find the most peaked bin.
  for (std::size_t b = 4; b + 1 < bins; ++b) {
    std::vector<double> around;
    for (std::size_t q = b / 2; q < std::min(bins, 2 * b + 1); ++q)
      if (q != b) around.push_back(psd[q]);
    if (around.size() < 4) continue;
    std::nth_element(around.begin(), around.begin() + static_cast<long>(around.size() / 2), around.end());
    const double med = around[around.size() / 2];
    if (med <= 0) continue;
    const double ratio = psd[b] / med;
    if (ratio > best) {
      best = ratio;
      best_f = static_cast<double>(b) / (static_cast<double>(len) * dt);
    }
  }
  // Averaged periodogram of white noise with `segments` averages: the maximum over ~bins bins of
  // the ratio to the local median stays below ~1 + 4/sqrt(segments); score counts in those units.
  const double white = 1.0 + 4.0 / std::sqrt(std::max(1, segments));
  f.score = std::max(0.0, (best - white) / (white - 1.0) * 3.0);
  f.points_to = {{Effect::hose_compliance, f.score}, {Effect::mount_compliance, f.score}};
  f.numbers = {{"peak_frequency", best_f}, {"peak_over_median", best}, {"segments", segments}};
  f.text = fmt::format("{} error spectrum: sharpest peak {:.3g} x local median at {:.4g} Hz", signal, best, best_f);
  for (std::size_t b = 1; b < bins; ++b) {
    f.x.push_back(static_cast<double>(b) / (static_cast<double>(len) * dt));
    f.y.push_back(std::sqrt(psd[b] / std::max(1, segments)));
  }
  f.x_label = "frequency";
  f.x_unit = "Hz";
  (void)sigma;
  return f;
}

namespace {
const std::vector<double>* find(const std::map<std::string, std::vector<double>>& m, const std::string& k) {
  auto it = m.find(k);
  return it == m.end() || it->second.empty() ? nullptr : &it->second;
}
}  // namespace

std::vector<Finding> run_diagnostics(const DiagnosticData& data) {
  std::vector<Finding> out;
  const auto* v = find(data.simulated, "v");
  const auto* x = find(data.simulated, "x");
  const auto* pA = find(data.simulated, "pA");
  const auto* pB = find(data.simulated, "pB");
  const auto* qA = find(data.simulated, "qA");
  const auto* command = data.command.empty() ? find(data.simulated, "u") : &data.command;
  for (const auto& [signal, e] : data.residual) {
    const double sigma = data.sigma.count(signal) ? data.sigma.at(signal) : 1.0;
    const std::string unit = data.units.count(signal) ? data.units.at(signal) : "";
    auto add = [&](Finding f) {
      f.y_unit = unit;
      out.push_back(std::move(f));
    };
    if (v) add(velocity_regression(signal, e, sigma, *v));
    if (const auto* sim = find(data.simulated, signal))
      add(lag_regression(signal, data.time, e, sigma, *sim, command ? *command : std::vector<double>{}));
    if (pA && pB) {
      std::vector<double> dp(e.size());
      for (std::size_t k = 0; k < e.size(); ++k) dp[k] = (*pA)[k] - (*pB)[k];
      add(regress_on(signal + " error vs load pressure pA - pB", signal, e, sigma, dp, "pA - pB", "Pa",
                     {{Effect::internal_leakage, 1.0}, {Effect::cross_port_bleed, 1.0}}));
    }
    if (qA) {
      std::vector<double> q2(e.size()), qa(e.size());
      for (std::size_t k = 0; k < e.size(); ++k) {
        q2[k] = (*qA)[k] * std::abs((*qA)[k]);
        qa[k] = std::abs((*qA)[k]);
      }
      add(regress_on(signal + " error vs flow squared qA|qA|", signal, e, sigma, q2, "qA|qA|", "m^6/s^2",
                     {{Effect::pressure_losses, 1.0}}));
      add(regress_on(signal + " error vs flow demand |qA| (supply sag)", signal, e, sigma, qa, "|qA|", "m^3/s",
                     {{Effect::supply_pressure_drop, signal == "pS" ? 1.0 : 0.7}}));
    }
    if (x) {
      const std::vector<double> xd = derivative(data.time, *x);
      std::vector<double> speed(e.size()), e2(e.size());
      for (std::size_t k = 0; k < e.size(); ++k) {
        speed[k] = std::abs(xd[k]);
        e2[k] = e[k] * e[k] / (sigma * sigma);
      }
      add(regress_on(signal + " squared error vs spool speed |dx/dt| (slew limit)", signal, e2, 1.0, speed, "|dx/dt|",
                     "1/s", {{Effect::slew_rate_limit, 1.0}}));
      add(null_band(signal, e, sigma, *x, 0.05 * max_abs(*x)));
    }
    if (command) add(hold_drift(signal, data.time, e, sigma, *command, 0.1));
    add(spectral_peak(signal, data.time, e, sigma));
  }
  std::stable_sort(out.begin(), out.end(), [](const Finding& a, const Finding& b) { return a.score > b.score; });
  return out;
}

std::map<Effect, double> effect_scores(const std::vector<Finding>& findings) {
  std::map<Effect, double> s;
  for (const auto& f : findings)
    for (const auto& [e, score] : f.points_to) s[e] = std::max(s[e], score);
  return s;
}

nlohmann::ordered_json to_json(const Finding& f) {
  nlohmann::ordered_json j;
  j["name"] = f.name;
  j["signal"] = f.signal;
  j["score"] = f.score;
  j["score_name"] = f.score_name;
  j["finding"] = f.text;
  j["numbers"] = f.numbers;
  nlohmann::ordered_json p = nlohmann::ordered_json::object();
  for (const auto& [e, s] : f.points_to) p[effect_name(e)] = s;
  j["points_to"] = p;
  if (!f.starts.empty()) j["suggested_starts"] = f.starts;
  return j;
}

}  // namespace hydroid::diagnosis
