#pragma once
// Parametric fits of the paper's Appendix models to measured FRFs (Plummer 2008, Sec. 4):
//
//   (a) valve:       x/u  -> wnv, zeta_v, D of V(s), eq. (17)
//   (b) mechanical:  ÿa/yc -> a, b, c by linear least squares (A13)-(A15), then Km, Kp, Cp, Cm (A12)
//   (c) hydraulic:   yc/u -> g, d, e by linear least squares (A32)-(A38, sign corrected), then
//                    Kv, Kh, Ch, effective bulk modulus B (A23), cross-port bleed Cb (A24)
//   (d) refinement:  the physical parameters of (a)-(c) fitted by Ceres (Levenberg-Marquardt,
//                    autodiff) directly to the complex FRF, starting from the linear answer;
//                    the mechanical refinement drops (A12) and fits Km, Cm, Kp, Cp independently.
//   (e) summary:     magnitude error [dB] and phase error [deg] of the model against the
//                    measurement over the band, RMS and max.
//
// Weighting. Every residual is the complex misfit divided by the line's 1σ error,
//     r_k = (H_model(jw_k) - H_k) / (|H_k| sigma_k),
// with sigma_k the normalised random error of the estimate (Bendat & Piersol eq. 9.90, from the
// coherence and the number of averages), floored at `minimum_relative_sigma` so that noise-free or
// analyser data with γ² = 1 do not get infinite weight. The cost 0.5 sum |r_k|^2 is then a
// chi-square. The linear least-squares problems weight each frequency's two equation rows by the
// same error propagated through the equation (|dE/dH| |H| sigma_k), re-evaluated at the previous
// estimate (iteratively reweighted, `reweighting_passes`), so the linear answer is close to the
// maximum-likelihood one and not dominated by the w^4 growth of (A15).
//
// Functions return a status with a reason (ok == false) for numerical outcomes; they do not throw.

#include <Eigen/Dense>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ident/frequency/frf.h"
#include "models/linear/actuator_appendix.h"

namespace hydroid::frequency {

struct FitOptions {
  double minimum_frequency = 0.0;                                 ///< band lower edge [Hz]
  double maximum_frequency = std::numeric_limits<double>::infinity();  ///< band upper edge [Hz]
  double minimum_coherence = 0.0;       ///< lines with a known γ² below this are left out
  double minimum_relative_sigma = 1e-3;  ///< floor on sigma_k (0.1 % ≈ 0.009 dB, 0.06 deg)
  int reweighting_passes = 3;           ///< linear LS: solves with weights from the last estimate
  int max_iterations = 200;             ///< Ceres iterations per refinement
  double max_delay = 0.02;              ///< valve: delay scan upper end [s]
  std::size_t delay_grid = 0;           ///< valve: scan points; 0 = step so w_max·dD = 0.05 rad
  /// valve: fit the static gain K of x/u too (eq. 17 has K = 1, the default); a stage whose
  /// command and spool scales differ needs it free.
  bool valve_free_gain = false;

  /// Empty string if valid, else what is wrong.
  std::string Validate() const;
};

/// (e): model against measurement over the lines used by a fit.
struct ResponseError {
  std::size_t lines = 0;
  double rms_magnitude_db = 0.0;  ///< sqrt(mean(20 log10(|Hm|/|H|)^2))
  double max_magnitude_db = 0.0;  ///< max |20 log10(|Hm|/|H|)|
  double rms_phase_deg = 0.0;     ///< RMS of arg(Hm/H) in (-180, 180]
  double max_phase_deg = 0.0;     ///< max |arg(Hm/H)|
};

struct ValveFit {
  bool ok = false;
  std::string reason;
  linear::ValveDynamicsParams<double> scan{0.0, 0.0, 0.0};     ///< delay scan + linear LS answer
  linear::ValveDynamicsParams<double> refined{0.0, 0.0, 0.0};  ///< Ceres refinement
  /// 1σ of the refined values from the chi-square's curvature (ceres::Covariance); 0 if the
  /// covariance could not be computed (rank-deficient Jacobian).
  linear::ValveDynamicsParams<double> refined_sigma{0.0, 0.0, 0.0};
  /// Covariance of the refined wnv, zeta_v, D [SI] (what a chained hydraulic stage propagates);
  /// zero if it could not be computed.
  Eigen::Matrix3d refined_covariance = Eigen::Matrix3d::Zero();
  double scan_gain = 1.0, refined_gain = 1.0, refined_gain_sigma = 0.0;  ///< K (1 unless free)
  double scan_cost = 0.0, refined_cost = 0.0;  ///< 0.5 sum |r_k|^2
  ResponseError scan_error, refined_error;
  std::size_t lines = 0;
};

struct MechanicalFit {
  bool ok = false;
  std::string reason;
  linear::MechanicalCoefficients<double> coefficients{0.0, 0.0, 0.0};  ///< a, b, c from (A15)
  linear::MechanicalCoefficients<double> coefficient_sigma{0.0, 0.0, 0.0};  ///< 1σ from the weighted LS
  linear::MechanicalParams<double> linear{0.0, 0.0, 0.0, 0.0, 0.0};   ///< from a, b, c and Mt with (A12)
  linear::MechanicalParams<double> refined{0.0, 0.0, 0.0, 0.0, 0.0};  ///< Ceres, Km Cm Kp Cp free
  /// 1σ of the refined Km, Cm, Kp, Cp (table_mass field: 0, it is known); a large value for Cm is
  /// the weak identifiability the paper mentions. 0 if the covariance could not be computed.
  linear::MechanicalParams<double> refined_sigma{0.0, 0.0, 0.0, 0.0, 0.0};
  /// Covariance of the refined Km, Cm, Kp, Cp [SI]; zero if it could not be computed.
  Eigen::Matrix4d refined_covariance = Eigen::Matrix4d::Zero();
  double linear_cost = 0.0, refined_cost = 0.0;
  ResponseError linear_error, refined_error;
  std::size_t lines = 0;
  std::vector<std::string> warnings;  ///< a rank-deficient refinement, named
};

/// Physical values derived from g, d, e.
struct HydraulicValues {
  double flow_coefficient = 0.0;  ///< Kv [m^3/(s Pa^0.5)]
  double stiffness = 0.0;         ///< Kh [N/m]
  double damping = 0.0;           ///< Ch [N s/m]
  double bulk_modulus = 0.0;      ///< B [Pa]
  double bleed = 0.0;             ///< Cb [m^3/(s Pa^0.5)]; < 0 means Ch exceeds A^2/Cl
};

struct HydraulicFit {
  bool ok = false;
  std::string reason;
  linear::ActuatorCoefficients<double> coefficients{0.0, 0.0, 0.0};       ///< g, d, e from (A38)
  linear::ActuatorCoefficients<double> coefficient_sigma{0.0, 0.0, 0.0};  ///< 1σ from the weighted LS
  HydraulicValues linear;   ///< from g, d, e
  HydraulicValues refined;  ///< Ceres on Kv, B, Cb (A, V, Cl, dP, Ps, Pr known)
  /// 1σ of `refined` (Kh, Ch propagated from B, Cb), with the upstream stages' uncertainty when
  /// it was given; 0 if unavailable.
  HydraulicValues refined_sigma;
  HydraulicValues own_sigma;       ///< 1σ of `refined` with V(s) and F(s) taken as exact
  /// Covariance of the refined Kv, B, Cb [SI] (as refined_sigma: upstream included when given);
  /// zero if unavailable.
  Eigen::Matrix3d refined_covariance = Eigen::Matrix3d::Zero();
  bool upstream_included = false;  ///< refined_sigma includes the upstream covariance
  double linear_cost = 0.0, refined_cost = 0.0;
  ResponseError linear_error, refined_error;
  std::size_t lines = 0;
  std::vector<std::string> warnings;  ///< a rank-deficient refinement, named
};

/// Covariance of the values a hydraulic stage takes from the valve and mechanical stages, [SI],
/// in the order wnv, zeta_v, D, Km, Cm, Kp, Cp.
using UpstreamCovariance = Eigen::Matrix<double, 7, 7>;

/// The upstream covariance of a chain fit_valve -> fit_mechanical -> fit_hydraulic (the two
/// upstream fits use different FRFs, so they are uncorrelated).
UpstreamCovariance upstream_covariance(const ValveFit& valve, const MechanicalFit& mechanics);

/// (a) V(s) from the measured x/u FRF (K V(s) with FitOptions::valve_free_gain). Whether the band
/// constrains wnv and zeta_v, and the reduced models, are in valve_model_selection.h.
ValveFit fit_valve(const Frf& x_over_u, const FitOptions& options = {});

/// (b)+(d) mechanical parameters from the measured ÿa/yc FRF (piston acceleration over relative
/// displacement, A11) with the table mass Mt known.
MechanicalFit fit_mechanical(const Frf& accel_over_yc, double table_mass, const FitOptions& options = {});

/// (c)+(d) hydraulic parameters from the measured yc/u FRF with V(s) and the mechanics (F(s))
/// known. `known` supplies A, V, Cl, dP, Ps, Pr; its B, Cb and Kv are ignored. With `upstream`
/// (the covariance of the valve and mechanical values, themselves estimates), the refined 1σ
/// include it by the delta method: the refinement's optimum moves by S du with
/// S = -(J^T J)^-1 J^T J_u (J_u by central differences of the weighted residuals).
HydraulicFit fit_hydraulic(const Frf& yc_over_u, const linear::ValveDynamicsParams<double>& valve,
                           const linear::MechanicalParams<double>& mechanics,
                           const linear::HydraulicParams<double>& known, const FitOptions& options = {},
                           const UpstreamCovariance* upstream = nullptr);

/// (e) for any model response evaluated on the measured lines.
ResponseError compare_response(const std::vector<std::complex<double>>& model,
                               const std::vector<std::complex<double>>& measured);

}  // namespace hydroid::frequency
