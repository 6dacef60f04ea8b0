#include "ident/frequency/frf_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ident/fit/uncertainty.h"
#include "ident/frequency/fit_lines.h"
#include "ident/frequency/valve_model_selection.h"

namespace hydroid::frequency {
namespace {

using detail::Line;
using detail::measured_of;
using detail::select_lines;
using detail::solver_options;
using detail::weighted_cost;
using detail::covariance_matrix;
using linear::ComplexPair;
constexpr double kPi = 3.14159265358979323846;
/// Refinements move each log-scaled parameter at most this far from the linear answer
/// (a factor e^7 ≈ 1100): keeps weakly identifiable ones (Cm) finite without biasing the others.
constexpr double kLogBound = 7.0;

std::complex<double> to_std(const ComplexPair<double>& z) { return {z.re, z.im}; }
ComplexPair<double> to_pair(const std::complex<double>& z) { return {z.real(), z.imag()}; }

struct LsSolution {
  bool ok = false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
};

/// Solves sum_k weight_k^2 |rhs_k - M_k p|^2 -> min with column scaling; sigma from (M^T W M)^-1.
LsSolution solve_weighted(const std::vector<linear::LsRows>& rows, const std::vector<double>& weight) {
  LsSolution s;
  const Eigen::Index n = Eigen::Index(rows.size());
  Eigen::MatrixXd m(2 * n, 3);
  Eigen::VectorXd rhs(2 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) m(2 * k + r, c) = weight[std::size_t(k)] * rows[std::size_t(k)].m[r][c];
      rhs(2 * k + r) = weight[std::size_t(k)] * rows[std::size_t(k)].rhs[r];
    }
  }
  if (!m.allFinite() || !rhs.allFinite()) return s;
  const Eigen::Vector3d scale = m.colwise().norm().transpose();
  if (!(scale.minCoeff() > 0.0)) return s;
  const Eigen::MatrixXd ms = m * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(ms);
  if (qr.rank() < 3) return s;
  const Eigen::Vector3d q = qr.solve(rhs);
  s.p = q.cwiseQuotient(scale);
  const Eigen::Matrix3d cov = (ms.transpose() * ms).inverse();
  s.sigma = cov.diagonal().cwiseSqrt().cwiseQuotient(scale);
  s.ok = s.p.allFinite();
  return s;
}

// ----------------------------------------------------------------------------------------- valve

// ------------------------------------------------------------------------------------ mechanical

struct MechanicalResidual {
  MechanicalResidual(const Line& l, double mt, const double* start) : line(l), table_mass(mt) {
    std::copy(start, start + 4, p0);
  }
  template <typename T>
  bool operator()(const T* const theta, T* r) const {
    using std::exp;
    const linear::MechanicalParams<T> p{T(table_mass), T(p0[0]) * exp(theta[0]), T(p0[1]) * exp(theta[1]),
                                        T(p0[2]) * exp(theta[2]), T(p0[3]) * exp(theta[3])};
    const ComplexPair<T> m = linear::piston_acceleration_response(T(line.w), p);
    const double scale = 1.0 / (std::abs(line.h) * line.sigma);
    r[0] = (m.re - T(line.h.real())) * T(scale);
    r[1] = (m.im - T(line.h.imag())) * T(scale);
    return true;
  }
  Line line;
  double table_mass;
  double p0[4];  ///< Km, Cm, Kp, Cp the log-parameters are relative to
};

std::vector<std::complex<double>> mechanical_model(const std::vector<Line>& lines,
                                                   const linear::MechanicalParams<double>& p) {
  std::vector<std::complex<double>> m;
  for (const auto& l : lines) m.push_back(to_std(linear::piston_acceleration_response(l.w, p)));
  return m;
}

// ------------------------------------------------------------------------------------- hydraulic

struct HydraulicResidual {
  HydraulicResidual(const Line& l, const ComplexPair<double>& v, const ComplexPair<double>& f,
                    const linear::HydraulicParams<double>& k, const double* start)
      : line(l), valve(v), force(f), known(k) {
    std::copy(start, start + 3, p0);
  }
  template <typename T>
  bool operator()(const T* const theta, T* r) const {
    using std::exp;
    linear::HydraulicParams<T> p{T(known.piston_area),      T(known.half_volume),      T(p0[1]) * exp(theta[1]),
                                 T(known.leakage),          T(p0[2]) * exp(theta[2]),  T(known.nominal_pressure),
                                 T(p0[0]) * exp(theta[0]),  T(known.supply_pressure), T(known.return_pressure)};
    const ComplexPair<T> v(T(valve.re), T(valve.im)), f(T(force.re), T(force.im));
    const ComplexPair<T> m = linear::actuator_response(T(line.w), v, f, linear::actuator_coefficients(p));
    const double scale = 1.0 / (std::abs(line.h) * line.sigma);
    r[0] = (m.re - T(line.h.real())) * T(scale);
    r[1] = (m.im - T(line.h.imag())) * T(scale);
    return true;
  }
  Line line;
  ComplexPair<double> valve, force;
  linear::HydraulicParams<double> known;
  double p0[3];  ///< Kv, B, Cb the log-parameters are relative to
};

HydraulicValues values_from(const linear::ActuatorCoefficients<double>& k, const linear::HydraulicParams<double>& h) {
  HydraulicValues v;
  v.stiffness = 1.0 / k.d;
  v.damping = 1.0 / k.e;
  v.flow_coefficient = linear::flow_coefficient_from_gain(k.g, h.piston_area, h.supply_pressure, h.return_pressure);
  v.bulk_modulus = linear::bulk_modulus_from_stiffness(v.stiffness, h.piston_area, h.half_volume);
  v.bleed = linear::bleed_from_damping(v.damping, h.piston_area, h.leakage, h.nominal_pressure);
  return v;
}

}  // namespace

std::string FitOptions::Validate() const {
  if (!(minimum_frequency >= 0.0) || !(maximum_frequency > minimum_frequency))
    return "frequency band must satisfy 0 <= minimum < maximum";
  if (!(minimum_coherence >= 0.0 && minimum_coherence < 1.0)) return "minimum coherence must be in [0, 1)";
  if (!(minimum_relative_sigma > 0.0)) return "minimum relative sigma must be > 0";
  if (reweighting_passes < 1) return "reweighting passes must be >= 1";
  if (max_iterations < 1) return "max iterations must be >= 1";
  if (!(max_delay > 0.0)) return "maximum valve delay must be > 0";
  return {};
}

ResponseError compare_response(const std::vector<std::complex<double>>& model,
                               const std::vector<std::complex<double>>& measured) {
  ResponseError e;
  const std::size_t n = std::min(model.size(), measured.size());
  double sm = 0.0, sp = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::complex<double> ratio = model[k] / measured[k];
    const double db = 20.0 * std::log10(std::abs(ratio));
    const double deg = std::arg(ratio) * 180.0 / kPi;
    sm += db * db;
    sp += deg * deg;
    e.max_magnitude_db = std::max(e.max_magnitude_db, std::abs(db));
    e.max_phase_deg = std::max(e.max_phase_deg, std::abs(deg));
  }
  e.lines = n;
  if (n > 0) {
    e.rms_magnitude_db = std::sqrt(sm / double(n));
    e.rms_phase_deg = std::sqrt(sp / double(n));
  }
  return e;
}

ValveFit fit_valve(const Frf& x_over_u, const FitOptions& options) {
  ValveFit fit;
  fit.reason = options.Validate();
  if (!fit.reason.empty()) return fit;
  const std::vector<Line> lines = select_lines(x_over_u, options, &fit.reason);
  if (lines.empty()) return fit;
  fit.lines = lines.size();
  // Delay scan with weighted linear LS, then Ceres (valve_model_selection.cc, second_order_delay).
  const ValveModelFit f =
      detail::fit_valve_model(lines, ValveModel::kSecondOrderDelay, options.valve_free_gain, options);
  if (!f.ok) {
    fit.reason = f.reason;
    return fit;
  }
  fit.scan = {f.start[0], f.start[1], f.start[2]};
  fit.refined = {f.value[0], f.value[1], f.value[2]};
  fit.refined_sigma = {f.sigma[0], f.sigma[1], f.sigma[2]};
  fit.refined_covariance = f.covariance.topLeftCorner<3, 3>();
  if (f.free_gain) {
    fit.scan_gain = f.start[3];
    fit.refined_gain = f.value[3];
    fit.refined_gain_sigma = f.sigma[3];
  }
  fit.scan_cost = f.start_cost;
  fit.refined_cost = f.cost;
  fit.scan_error = f.start_error;
  fit.refined_error = f.error;
  fit.ok = true;
  return fit;
}

MechanicalFit fit_mechanical(const Frf& accel_over_yc, double table_mass, const FitOptions& options) {
  MechanicalFit fit;
  fit.reason = options.Validate();
  if (!fit.reason.empty()) return fit;
  if (!(table_mass > 0.0)) {
    fit.reason = "table mass must be > 0";
    return fit;
  }
  const std::vector<Line> lines = select_lines(accel_over_yc, options, &fit.reason);
  if (lines.empty()) return fit;
  fit.lines = lines.size();

  // (A15) with weights 1/(|dE/dG| |G| sigma), dE/dG = w^2 (1 + a) - c - j b w (E = rhs - M p).
  std::vector<linear::LsRows> rows;
  for (const auto& l : lines) rows.push_back(linear::mechanical_ls_rows(l.w, l.h.real(), l.h.imag()));
  Eigen::Vector3d abc = Eigen::Vector3d::Zero();
  LsSolution s;
  for (int pass = 0; pass < options.reweighting_passes; ++pass) {
    std::vector<double> weight;
    for (const auto& l : lines) {
      const std::complex<double> dedg(l.w * l.w * (1.0 + abc(0)) - abc(2), -abc(1) * l.w);
      weight.push_back(1.0 / (std::abs(dedg) * std::abs(l.h) * l.sigma));
    }
    s = solve_weighted(rows, weight);
    if (!s.ok) {
      fit.reason = "the (A15) least-squares matrix is rank deficient over the band";
      return fit;
    }
    abc = s.p;
  }
  fit.coefficients = {abc(0), abc(1), abc(2)};
  fit.coefficient_sigma = {s.sigma(0), s.sigma(1), s.sigma(2)};
  if (!(abc(0) > 0.0 && abc(1) > 0.0 && abc(2) > 0.0)) {
    std::ostringstream m;
    m << "least squares gives non-physical a = " << abc(0) << ", b = " << abc(1) << ", c = " << abc(2)
      << " (all must be > 0); check the band and the coherence";
    fit.reason = m.str();
    return fit;
  }
  fit.linear = linear::mechanical_from_coefficients(fit.coefficients, table_mass);
  fit.linear_cost = weighted_cost(lines, mechanical_model(lines, fit.linear));
  fit.linear_error = compare_response(mechanical_model(lines, fit.linear), measured_of(lines));

  const double start[4] = {fit.linear.mount_stiffness, fit.linear.mount_damping, fit.linear.pushrod_stiffness,
                           fit.linear.pushrod_damping};
  double theta[4] = {0.0, 0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (const auto& l : lines)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MechanicalResidual, 2, 4>(
                                 new MechanicalResidual(l, table_mass, start)),
                             nullptr, theta);
  for (int i = 0; i < 4; ++i) {
    problem.SetParameterLowerBound(theta, i, -kLogBound);
    problem.SetParameterUpperBound(theta, i, kLogBound);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options), &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    fit.reason = "mechanical refinement failed: " + summary.message;
    return fit;
  }
  fit.refined = {table_mass, start[0] * std::exp(theta[0]), start[1] * std::exp(theta[1]),
                 start[2] * std::exp(theta[2]), start[3] * std::exp(theta[3])};
  // theta are log-parameters: dp = p dtheta to first order.
  const Eigen::Vector4d p(fit.refined.mount_stiffness, fit.refined.mount_damping, fit.refined.pushrod_stiffness,
                          fit.refined.pushrod_damping);
  if (const std::optional<Eigen::MatrixXd> c = covariance_matrix(problem, theta, 4)) {
    fit.refined_covariance = p.asDiagonal() * Eigen::Matrix4d(*c) * p.asDiagonal();
    const Eigen::Vector4d sd = fit.refined_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
    fit.refined_sigma = {0.0, sd[0], sd[1], sd[2], sd[3]};
  } else {
    fit.warnings.push_back("mechanical refinement: the Jacobian is rank deficient, no standard errors");
  }
  for (auto& w : fit::rank_warnings(fit::problem_jacobian(&problem), {"mount.stiffness", "mount.damping",
                                                                      "pushrod.stiffness", "pushrod.damping"}))
    fit.warnings.push_back("mechanical refinement: " + w);
  fit.refined_cost = weighted_cost(lines, mechanical_model(lines, fit.refined));
  fit.refined_error = compare_response(mechanical_model(lines, fit.refined), measured_of(lines));
  fit.ok = true;
  return fit;
}

UpstreamCovariance upstream_covariance(const ValveFit& valve, const MechanicalFit& mechanics) {
  UpstreamCovariance c = UpstreamCovariance::Zero();
  c.topLeftCorner<3, 3>() = valve.refined_covariance;
  c.bottomRightCorner<4, 4>() = mechanics.refined_covariance;
  return c;
}

HydraulicFit fit_hydraulic(const Frf& yc_over_u, const linear::ValveDynamicsParams<double>& valve,
                           const linear::MechanicalParams<double>& mechanics,
                           const linear::HydraulicParams<double>& known, const FitOptions& options,
                           const UpstreamCovariance* upstream) {
  HydraulicFit fit;
  fit.reason = options.Validate();
  if (!fit.reason.empty()) return fit;
  if (!(known.piston_area > 0.0 && known.half_volume > 0.0 && known.leakage >= 0.0 && known.nominal_pressure > 0.0 &&
        known.supply_pressure > known.return_pressure)) {
    fit.reason = "known hydraulic values need A > 0, V > 0, Cl >= 0, dP > 0 and Ps > Pr";
    return fit;
  }
  const std::vector<Line> lines = select_lines(yc_over_u, options, &fit.reason);
  if (lines.empty()) return fit;
  fit.lines = lines.size();

  std::vector<ComplexPair<double>> v, f;
  std::vector<linear::LsRows> rows;
  for (const auto& l : lines) {
    v.push_back(linear::valve_response(l.w, valve));
    f.push_back(linear::table_force_response(l.w, mechanics));
    rows.push_back(linear::hydraulic_ls_rows(l.w, v.back(), f.back(), to_pair(l.h)));
  }
  // (A38) with weights 1/(|dE/dH| |H| sigma), dE/dH = 1 + (d + e/(jw)) F (E = rhs - M p).
  Eigen::Vector3d gde = Eigen::Vector3d::Zero();
  LsSolution s;
  for (int pass = 0; pass < options.reweighting_passes; ++pass) {
    std::vector<double> weight;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::complex<double> dedh =
          1.0 + (gde(1) + gde(2) / std::complex<double>(0.0, lines[k].w)) * to_std(f[k]);
      weight.push_back(1.0 / (std::abs(dedh) * std::abs(lines[k].h) * lines[k].sigma));
    }
    s = solve_weighted(rows, weight);
    if (!s.ok) {
      fit.reason = "the (A38) least-squares matrix is rank deficient over the band";
      return fit;
    }
    gde = s.p;
  }
  fit.coefficients = {gde(0), gde(1), gde(2)};
  fit.coefficient_sigma = {s.sigma(0), s.sigma(1), s.sigma(2)};
  if (!(gde(0) > 0.0 && gde(1) > 0.0 && gde(2) > 0.0)) {
    std::ostringstream m;
    m << "least squares gives non-physical g = " << gde(0) << ", d = " << gde(1) << ", e = " << gde(2)
      << " (all must be > 0); check the band, the coherence and V(s), F(s)";
    fit.reason = m.str();
    return fit;
  }
  fit.linear = values_from(fit.coefficients, known);

  auto model_of = [&](const linear::ActuatorCoefficients<double>& k) {
    std::vector<std::complex<double>> m;
    for (std::size_t i = 0; i < lines.size(); ++i) m.push_back(to_std(linear::actuator_response(lines[i].w, v[i], f[i], k)));
    return m;
  };
  fit.linear_cost = weighted_cost(lines, model_of(fit.coefficients));
  fit.linear_error = compare_response(model_of(fit.coefficients), measured_of(lines));

  // Refinement in Kv, B, Cb. A linear Cb <= 0 (damping above what the leakage alone gives) starts
  // the refinement at a bleed equal to 1 % of the leakage's linearised flow instead.
  const double bleed_floor = 0.01 * known.leakage * 2.0 * std::sqrt(known.nominal_pressure);
  const double start[3] = {fit.linear.flow_coefficient, fit.linear.bulk_modulus,
                           fit.linear.bleed > bleed_floor ? fit.linear.bleed : std::max(bleed_floor, 1e-15)};
  double theta[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (std::size_t i = 0; i < lines.size(); ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HydraulicResidual, 2, 3>(
                                 new HydraulicResidual(lines[i], v[i], f[i], known, start)),
                             nullptr, theta);
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(theta, i, -kLogBound);
    problem.SetParameterUpperBound(theta, i, kLogBound);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options), &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    fit.reason = "hydraulic refinement failed: " + summary.message;
    return fit;
  }
  linear::HydraulicParams<double> refined = known;
  refined.flow_coefficient = start[0] * std::exp(theta[0]);
  refined.bulk_modulus = start[1] * std::exp(theta[1]);
  refined.bleed = start[2] * std::exp(theta[2]);
  const linear::ActuatorCoefficients<double> k = linear::actuator_coefficients(refined);
  fit.refined = values_from(k, known);
  fit.refined.bleed = refined.bleed;  // exact, not round-tripped through Ch
  const Eigen::MatrixXd jacobian = fit::problem_jacobian(&problem);  // log-parameter columns
  for (auto& w : fit::rank_warnings(jacobian, {"valve.flow_coefficient", "cylinder.bulk_modulus", "cylinder.bleed_coefficient"}))
    fit.warnings.push_back("hydraulic refinement: " + w);
  const std::optional<Eigen::MatrixXd> own = covariance_matrix(problem, theta, 3);
  if (!own) fit.warnings.push_back("hydraulic refinement: the Jacobian is rank deficient, no standard errors");
  // Log-parameters: sigma_p = p sigma_theta. Kh is proportional to B (A23); Ch = A^2/(Cl + Cb')
  // (A24) gives dCh/Ch = -Cb'/(Cl + Cb') dCb/Cb.
  const double bleed_share = linear::linearised_bleed(refined) / (refined.leakage + linear::linearised_bleed(refined));
  const Eigen::Vector3d values(fit.refined.flow_coefficient, fit.refined.bulk_modulus, fit.refined.bleed);
  auto sigmas = [&](const Eigen::MatrixXd& log_covariance) {
    const Eigen::Vector3d sd = log_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
    HydraulicValues out;
    out.flow_coefficient = fit.refined.flow_coefficient * sd[0];
    out.bulk_modulus = fit.refined.bulk_modulus * sd[1];
    out.stiffness = fit.refined.stiffness * sd[1];
    out.bleed = fit.refined.bleed * sd[2];
    out.damping = fit.refined.damping * bleed_share * sd[2];
    return out;
  };
  if (own) {
    fit.own_sigma = sigmas(*own);
    Eigen::MatrixXd total = *own;  // log units
    if (upstream != nullptr) {
      // J_u: weighted residuals at the estimate against wnv, zeta_v, D, Km, Cm, Kp, Cp [SI].
      auto residuals_at = [&](const Eigen::Matrix<double, 7, 1>& u) {
        const linear::ValveDynamicsParams<double> vu{u[0], u[1], u[2]};
        linear::MechanicalParams<double> mu = mechanics;
        mu.mount_stiffness = u[3];
        mu.mount_damping = u[4];
        mu.pushrod_stiffness = u[5];
        mu.pushrod_damping = u[6];
        Eigen::VectorXd r(static_cast<Eigen::Index>(2 * lines.size()));
        for (std::size_t i = 0; i < lines.size(); ++i) {
          const HydraulicResidual residual(lines[i], linear::valve_response(lines[i].w, vu),
                                           linear::table_force_response(lines[i].w, mu), known, start);
          residual(theta, r.data() + 2 * i);
        }
        return r;
      };
      Eigen::Matrix<double, 7, 1> u0;
      u0 << valve.natural_frequency, valve.damping_ratio, valve.delay, mechanics.mount_stiffness,
          mechanics.mount_damping, mechanics.pushrod_stiffness, mechanics.pushrod_damping;
      Eigen::MatrixXd ju(jacobian.rows(), 7);
      for (int j = 0; j < 7; ++j) {
        // Relative step; the delay's from the valve period's scale (D may be 0).
        const double h = j == 2 ? 1e-6 / std::max(valve.natural_frequency, 1.0) : 1e-6 * std::max(std::abs(u0[j]), 1e-300);
        Eigen::Matrix<double, 7, 1> up = u0, down = u0;
        up[j] += h;
        down[j] -= h;
        ju.col(j) = (residuals_at(up) - residuals_at(down)) / (2.0 * h);
      }
      total = fit::with_upstream_covariance(*own, jacobian, ju, *upstream);
      fit.upstream_included = true;
    }
    fit.refined_sigma = sigmas(total);
    fit.refined_covariance = values.asDiagonal() * Eigen::Matrix3d(total) * values.asDiagonal();
  }
  fit.refined_cost = weighted_cost(lines, model_of(k));
  fit.refined_error = compare_response(model_of(k), measured_of(lines));
  fit.ok = true;
  return fit;
}

}  // namespace hydroid::frequency
