#include "ident/frequency/valve_model_selection.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "ident/frequency/fit_lines.h"
#include "ident/quality/null_space.h"
#include "models/linear/actuator_appendix.h"
#include "models/linear/valve_lag.h"

namespace hydroid::frequency {
namespace {

using detail::Line;
using linear::ComplexPair;
constexpr double kPi = 3.14159265358979323846;

/// Coefficients of the scan's linear problem e^{-jwD}/X = c0 + c1 jw - c2 w^2 at one delay.
struct Polynomial {
  double c0 = 1.0, c1 = 0.0, c2 = 0.0, delay = 0.0;
};

// Each shape: its parameter count N, names, response on a parameter array, start values from the
// scan's polynomial (false if that polynomial has no physical counterpart) and bounds (the delay's
// upper one is max_delay: the refinement stays inside the range the scan searched).
struct SecondOrderDelay {
  static constexpr int N = 3;
  static constexpr bool has_delay = true, quadratic = true;
  static std::vector<std::string> names() { return {"valve.natural_frequency", "valve.damping_ratio", "valve.delay"}; }
  template <typename T>
  static ComplexPair<T> response(const T& w, const T* p) {
    return linear::valve_response(w, linear::ValveDynamicsParams<T>{p[0], p[1], p[2]});
  }
  static bool start(const Polynomial& c, double* p) {
    const double alpha = c.c2 / c.c0, beta = c.c1 / c.c0;  // 1/wnv^2, 2 zeta_v/wnv
    if (!(alpha > 0.0) || !(beta > 0.0)) return false;
    p[0] = 1.0 / std::sqrt(alpha);
    p[1] = 0.5 * beta * p[0];
    p[2] = c.delay;
    return true;
  }
  static void bound(ceres::Problem& problem, double* p, double max_delay) {
    problem.SetParameterLowerBound(p, 0, 1e-3 * p[0]);
    problem.SetParameterLowerBound(p, 1, 1e-4);
    problem.SetParameterLowerBound(p, 2, 0.0);
    problem.SetParameterUpperBound(p, 2, max_delay);
  }
};

struct FirstOrderDelay {
  static constexpr int N = 2;
  static constexpr bool has_delay = true, quadratic = false;
  static std::vector<std::string> names() { return {"valve.pole", "valve.delay"}; }
  template <typename T>
  static ComplexPair<T> response(const T& w, const T* p) {
    return linear::first_order_lag_response(w, p[0], p[1]);
  }
  static bool start(const Polynomial& c, double* p) {
    if (!(c.c1 > 0.0)) return false;
    p[0] = c.c0 / c.c1;  // 1/p = c1/c0
    p[1] = c.delay;
    return true;
  }
  static void bound(ceres::Problem& problem, double* p, double max_delay) {
    problem.SetParameterLowerBound(p, 0, 1e-3 * p[0]);
    problem.SetParameterLowerBound(p, 1, 0.0);
    problem.SetParameterUpperBound(p, 1, max_delay);
  }
};

/// Time constants of 1 + beta s + alpha s^2 as two real ones. Complex roots (beta^2 < 4 alpha)
/// or alpha <= 0 have no real pair: the start then splits beta unevenly (0.6/0.4, or 0.999/0.001),
/// never equally, because equal poles are a symmetric point the gradient cannot leave.
void real_time_constants(double alpha, double beta, double* tau_1, double* tau_2) {
  const double discriminant = beta * beta - 4.0 * alpha;
  if (alpha > 0.0 && discriminant > 0.0) {
    *tau_1 = 0.5 * (beta + std::sqrt(discriminant));
    *tau_2 = 0.5 * (beta - std::sqrt(discriminant));
  } else if (alpha > 0.0) {
    *tau_1 = 0.6 * beta;
    *tau_2 = 0.4 * beta;
  } else {
    *tau_1 = 0.999 * beta;
    *tau_2 = 0.001 * beta;
  }
}

template <bool WithDelay>
struct RealPolePair {
  static constexpr int N = WithDelay ? 3 : 2;
  static constexpr bool has_delay = WithDelay, quadratic = true;
  static std::vector<std::string> names() {
    if (WithDelay) return {"valve.pole_1", "valve.pole_2", "valve.delay"};
    return {"valve.pole_1", "valve.pole_2"};
  }
  template <typename T>
  static ComplexPair<T> response(const T& w, const T* p) {
    return linear::real_pole_pair_response(w, p[0], p[1], WithDelay ? p[2] : T(0));
  }
  static bool start(const Polynomial& c, double* p) {
    const double beta = c.c1 / c.c0;
    if (!(beta > 0.0)) return false;
    double tau_1 = 0.0, tau_2 = 0.0;
    real_time_constants(c.c2 / c.c0, beta, &tau_1, &tau_2);
    p[0] = 1.0 / tau_1;
    p[1] = 1.0 / tau_2;
    if (WithDelay) p[2] = c.delay;
    return true;
  }
  static void bound(ceres::Problem& problem, double* p, double max_delay) {
    problem.SetParameterLowerBound(p, 0, 1e-3 * p[0]);
    problem.SetParameterLowerBound(p, 1, 1e-3 * p[1]);
    if (WithDelay) {
      problem.SetParameterLowerBound(p, 2, 0.0);
      problem.SetParameterUpperBound(p, 2, max_delay);
    }
  }
};

/// Complex misfit over the line's 1σ; the gain is p[N] when free, else 1.
template <class Shape>
struct LagResidual {
  LagResidual(const Line& l, bool free) : line(l), free_gain(free) {}
  template <typename T>
  bool operator()(const T* const p, T* r) const {
    const T gain = free_gain ? p[Shape::N] : T(1);
    const ComplexPair<T> m = gain * Shape::response(T(line.w), p);
    const double scale = 1.0 / (std::abs(line.h) * line.sigma);
    r[0] = (m.re - T(line.h.real())) * T(scale);
    r[1] = (m.im - T(line.h.imag())) * T(scale);
    return true;
  }
  Line line;
  bool free_gain;
};

template <class Shape>
std::vector<std::complex<double>> model_on(const std::vector<Line>& lines, const double* p, bool free_gain) {
  std::vector<std::complex<double>> m;
  const double gain = free_gain ? p[Shape::N] : 1.0;
  for (const auto& l : lines) {
    const ComplexPair<double> v = Shape::response(l.w, p);
    m.emplace_back(gain * v.re, gain * v.im);
  }
  return m;
}

/// Weighted LS for c0 (free gain only), c1, c2 (quadratic shapes only) at one delay. The
/// equation error propagates X's error as sigma/|X|, so rows are weighted by |X|/sigma.
Polynomial scan_polynomial(const std::vector<Line>& lines, double delay, bool quadratic, bool free_gain) {
  double s00 = 0.0, s02 = 0.0, s22 = 0.0, r0 = 0.0, r2 = 0.0, s11 = 0.0, r1 = 0.0;
  for (const auto& l : lines) {
    const std::complex<double> z = std::polar(1.0, -l.w * delay) / l.h;
    const double wt2 = std::norm(l.h) / (l.sigma * l.sigma);
    const double w2 = l.w * l.w;
    s00 += wt2;
    s02 += wt2 * w2;
    s22 += wt2 * w2 * w2;
    r0 += wt2 * z.real();
    r2 += wt2 * w2 * z.real();
    s11 += wt2 * w2;
    r1 += wt2 * l.w * z.imag();
  }
  Polynomial c;
  c.delay = delay;
  c.c1 = r1 / s11;  // Im: c1 w = Im z
  if (!quadratic) {
    c.c0 = free_gain ? r0 / s00 : 1.0;  // Re: c0 = Re z
  } else if (!free_gain) {
    c.c2 = (s02 - r2) / s22;  // Re: 1 - c2 w^2 = Re z
  } else {
    // Re: c0 - c2 w^2 = Re z, normal equations in (c0, c2).
    const double det = s00 * s22 - s02 * s02;
    c.c0 = (r0 * s22 - s02 * r2) / det;
    c.c2 = (r0 * s02 - s00 * r2) / det;
  }
  return c;
}

template <class Shape>
ValveModelFit fit_shape(const std::vector<Line>& lines, ValveModel model, bool free_gain, const FitOptions& o) {
  ValveModelFit fit;
  fit.model = model;
  fit.free_gain = free_gain;
  fit.lines = lines.size();
  fit.names = Shape::names();
  if (free_gain) fit.names.push_back("valve.dc_gain");
  const int size = Shape::N + (free_gain ? 1 : 0);

  // Delay scan (the phase makes the cost multimodal in D, hence the grid).
  double w_max = 0.0;
  for (const auto& l : lines) w_max = std::max(w_max, l.w);
  const std::size_t grid = !Shape::has_delay ? 1
                           : o.delay_grid > 0 ? o.delay_grid
                                              : std::size_t(std::ceil(o.max_delay * w_max / 0.05)) + 1;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> p(std::size_t(size), 0.0), trial(std::size_t(size), 0.0);
  for (std::size_t i = 0; i < grid; ++i) {
    const double delay = grid == 1 ? 0.0 : o.max_delay * double(i) / double(grid - 1);
    const Polynomial c = scan_polynomial(lines, delay, Shape::quadratic, free_gain);
    if (!(c.c0 > 0.0) || !Shape::start(c, trial.data())) continue;
    if (free_gain) trial[std::size_t(Shape::N)] = 1.0 / c.c0;
    const double cost = detail::weighted_cost(lines, model_on<Shape>(lines, trial.data(), free_gain));
    if (cost < best) {
      best = cost;
      p = trial;
    }
  }
  if (!std::isfinite(best)) {
    fit.reason = std::string("no start for ") + valve_model_name(model) +
                 ": the linear least squares give no positive time constants at any delay in [0, max_delay]";
    return fit;
  }
  fit.start = p;
  fit.start_cost = best;
  fit.start_error = compare_response(model_on<Shape>(lines, p.data(), free_gain), detail::measured_of(lines));

  ceres::Problem problem;
  for (const auto& l : lines) {
    auto* functor = new LagResidual<Shape>(l, free_gain);
    ceres::CostFunction* cost =
        free_gain ? static_cast<ceres::CostFunction*>(
                        new ceres::AutoDiffCostFunction<LagResidual<Shape>, 2, Shape::N + 1>(functor))
                  : new ceres::AutoDiffCostFunction<LagResidual<Shape>, 2, Shape::N>(functor);
    problem.AddResidualBlock(cost, nullptr, p.data());
  }
  Shape::bound(problem, p.data(), o.max_delay);  // the delay stays in the scanned [0, max_delay]
  if (free_gain) problem.SetParameterLowerBound(p.data(), Shape::N, 1e-3 * p[std::size_t(Shape::N)]);
  ceres::Solver::Summary summary;
  ceres::Solve(detail::solver_options(o), &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    fit.reason = std::string(valve_model_name(model)) + " refinement failed: " + summary.message;
    return fit;
  }
  const std::optional<Eigen::MatrixXd> covariance = detail::covariance_matrix(problem, p.data(), size);
  fit.covariance_ok = covariance.has_value();
  if (!fit.covariance_ok) fit.rank_deficiency = quality::rank_deficiency(problem, {p.data()}, fit.names);
  fit.covariance = covariance ? *covariance : Eigen::MatrixXd::Zero(size, size);
  fit.sigma.assign(std::size_t(size), 0.0);
  for (int i = 0; i < size; ++i) fit.sigma[std::size_t(i)] = std::sqrt(std::max(0.0, fit.covariance(i, i)));
  // The pair is symmetric in p1, p2: report p1 <= p2.
  if (model == ValveModel::kRealPolePair || model == ValveModel::kRealPolePairDelay) {
    if (p[0] > p[1]) {
      std::swap(p[0], p[1]);
      std::swap(fit.sigma[0], fit.sigma[1]);
      fit.covariance.row(0).swap(fit.covariance.row(1));
      fit.covariance.col(0).swap(fit.covariance.col(1));
    }
    if (fit.start[0] > fit.start[1]) std::swap(fit.start[0], fit.start[1]);
  }
  fit.value = p;
  const auto model_response = model_on<Shape>(lines, p.data(), free_gain);
  fit.cost = detail::weighted_cost(lines, model_response);
  fit.error = compare_response(model_response, detail::measured_of(lines));
  fit.ok = true;
  return fit;
}

std::string relative_sigma_text(const ValveModelFit& f, std::size_t i) {
  return fmt::format("1 sigma {:.3g} = {:.0f} % of {:.6g}", f.sigma[i], 100.0 * f.sigma[i] / std::abs(f.value[i]),
                     f.value[i]);
}

bool loose(const ValveModelFit& f, std::size_t i) {
  // A value at 0 (a delay on its lower bound) has no relative error to judge.
  if (f.value[i] == 0.0) return !f.covariance_ok;
  return !f.covariance_ok || f.sigma[i] > kMaximumRelativeSigma * std::abs(f.value[i]);
}

/// The second-order fit's wnv and zeta_v against the band (rules in the header).
void second_order_warnings(const ValveModelFit& f, double band_top, std::vector<std::string>* warnings) {
  const double wn = f.value[0], zeta = f.value[1];
  std::string wn_why;
  if (band_top < wn / kIdentifiableCornerFactor) {
    wn_why = fmt::format("the band ends at {:.4g} rad/s ({:.4g} Hz), below wnv/{:g} = {:.4g} rad/s, so the "
                         "second-order corner is not in the data",
                         band_top, band_top / (2.0 * kPi), kIdentifiableCornerFactor, wn / kIdentifiableCornerFactor);
  } else if (zeta > 1.0 && wn * (zeta + std::sqrt(zeta * zeta - 1.0)) > band_top) {
    const double root = std::sqrt(zeta * zeta - 1.0);
    wn_why = fmt::format("the fit is overdamped (zeta_v > 1: real poles {:.4g} and {:.4g} rad/s) and its upper pole "
                         "lies above the band's top {:.4g} rad/s ({:.4g} Hz), so whether the valve has a real pole "
                         "or a resonance there is not in the data",
                         wn * (zeta - root), wn * (zeta + root), band_top, band_top / (2.0 * kPi));
  } else if (!f.covariance_ok) {
    wn_why = "the Jacobian is rank deficient (no covariance)";
  } else if (loose(f, 0)) {
    wn_why = relative_sigma_text(f, 0) + fmt::format(" (above {:.0f} %)", 100.0 * kMaximumRelativeSigma);
  }
  if (!wn_why.empty()) {
    warnings->push_back(fmt::format("valve.natural_frequency not identified (second-order fit gave {:.6g} rad/s): {}",
                                    wn, wn_why));
    warnings->push_back(fmt::format(
        "valve.damping_ratio not identified (second-order fit gave {:.6g}): with wnv not identified only "
        "the low-frequency lag 2 zeta_v/wnv = {:.4g} s is constrained",
        zeta, 2.0 * zeta / wn));
  } else if (loose(f, 1)) {
    warnings->push_back(fmt::format("valve.damping_ratio not identified: {} (above {:.0f} %)", relative_sigma_text(f, 1),
                                    100.0 * kMaximumRelativeSigma));
  }
}

}  // namespace

const char* valve_model_name(ValveModel model) {
  switch (model) {
    case ValveModel::kSecondOrderDelay: return "second_order_delay";
    case ValveModel::kFirstOrderDelay: return "first_order_delay";
    case ValveModel::kRealPolePair: return "real_pole_pair";
    case ValveModel::kRealPolePairDelay: return "real_pole_pair_delay";
  }
  return "?";
}

const char* valve_model_formula(ValveModel model) {
  switch (model) {
    case ValveModel::kSecondOrderDelay: return "K e^{-sD} / (s^2/wnv^2 + 2 zeta_v s/wnv + 1), eq. (17)";
    case ValveModel::kFirstOrderDelay: return "K e^{-sD} / (1 + s/p)";
    case ValveModel::kRealPolePair: return "K / ((1 + s/p1)(1 + s/p2))";
    case ValveModel::kRealPolePairDelay: return "K e^{-sD} / ((1 + s/p1)(1 + s/p2))";
  }
  return "?";
}

double ValveModelFit::value_of(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return value[i];
  if (name == "valve.dc_gain") return 1.0;
  if (name == "valve.delay" && model == ValveModel::kRealPolePair) return 0.0;
  assert(false && "parameter not in this valve model");
  return 0.0;
}

std::complex<double> ValveModelFit::response(double w) const {
  const double gain = value_of("valve.dc_gain");
  ComplexPair<double> v;
  switch (model) {
    case ValveModel::kSecondOrderDelay: v = SecondOrderDelay::response(w, value.data()); break;
    case ValveModel::kFirstOrderDelay: v = FirstOrderDelay::response(w, value.data()); break;
    case ValveModel::kRealPolePair: v = RealPolePair<false>::response(w, value.data()); break;
    case ValveModel::kRealPolePairDelay: v = RealPolePair<true>::response(w, value.data()); break;
  }
  return {gain * v.re, gain * v.im};
}

namespace detail {
ValveModelFit fit_valve_model(const std::vector<Line>& lines, ValveModel model, bool free_gain,
                              const FitOptions& options) {
  switch (model) {
    case ValveModel::kSecondOrderDelay: return fit_shape<SecondOrderDelay>(lines, model, free_gain, options);
    case ValveModel::kFirstOrderDelay: return fit_shape<FirstOrderDelay>(lines, model, free_gain, options);
    case ValveModel::kRealPolePair: return fit_shape<RealPolePair<false>>(lines, model, free_gain, options);
    case ValveModel::kRealPolePairDelay: return fit_shape<RealPolePair<true>>(lines, model, free_gain, options);
  }
  return {};
}
}  // namespace detail

ValveSelection select_valve_model(const Frf& x_over_u, const FitOptions& options) {
  ValveSelection s;
  s.reason = options.Validate();
  if (!s.reason.empty()) return s;
  const std::vector<Line> lines = detail::select_lines(x_over_u, options, &s.reason);
  if (lines.empty()) return s;
  for (const auto& l : lines) s.band_top = std::max(s.band_top, l.w);
  s.residuals = 2 * lines.size();
  const double log_n = std::log(double(s.residuals));
  for (ValveModel m : {ValveModel::kSecondOrderDelay, ValveModel::kFirstOrderDelay, ValveModel::kRealPolePair,
                       ValveModel::kRealPolePairDelay}) {
    ValveModelFit f = detail::fit_valve_model(lines, m, options.valve_free_gain, options);
    f.criterion = f.ok ? 2.0 * f.cost + double(f.names.size()) * log_n : std::numeric_limits<double>::infinity();
    s.candidates.push_back(std::move(f));
  }
  if (!s.candidates.front().ok) {
    s.reason = s.candidates.front().reason;
    return s;
  }
  for (std::size_t i = 1; i < s.candidates.size(); ++i)
    if (s.candidates[i].criterion < s.candidates[s.chosen].criterion) s.chosen = i;
  // Runner-up: the best of the others, for the margin.
  std::size_t next = s.chosen == 0 ? 1 : 0;
  for (std::size_t i = 0; i < s.candidates.size(); ++i)
    if (i != s.chosen && s.candidates[i].criterion < s.candidates[next].criterion) next = i;
  const ValveModelFit& chosen = s.chosen_fit();
  s.why = fmt::format("lowest BIC = chi^2 + k ln n (n = {} residuals): {:.2f} with k = {}; next {} {:.2f} "
                      "(delta {:.2f}{})",
                      s.residuals, chosen.criterion, chosen.names.size(), valve_model_name(s.candidates[next].model),
                      s.candidates[next].criterion, s.candidates[next].criterion - chosen.criterion,
                      s.candidates[next].criterion - chosen.criterion > 10.0 ? ", > 10: very strong" : "");

  second_order_warnings(s.candidates.front(), s.band_top, &s.warnings);
  if (s.chosen != 0) {
    for (std::size_t i = 0; i < chosen.names.size(); ++i)
      if (loose(chosen, i))
        s.warnings.push_back(fmt::format("{} of the chosen {} is poorly constrained: {}", chosen.names[i],
                                         valve_model_name(chosen.model),
                                         chosen.covariance_ok ? relative_sigma_text(chosen, i)
                                         : chosen.rank_deficiency.empty() ? std::string("rank-deficient Jacobian")
                                                                          : chosen.rank_deficiency));
  }
  s.ok = true;
  return s;
}

}  // namespace hydroid::frequency
