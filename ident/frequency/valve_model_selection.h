#pragma once
// Valve-stage model selection (issue 13, item 4): whether the band constrains the paper's
// second-order spool model V(s) (eq. 17), and which of the candidate lags the data support.
//
// Candidates, each fitted to the same x/u lines by the same weighted complex residuals as
// fit_valve (frf_fit.h, "Weighting"), with the static gain K fixed at 1 or free
// (FitOptions::valve_free_gain), models/linear/valve_lag.h:
//   second_order_delay    K e^{-sD} / (s^2/wnv^2 + 2 zeta_v s/wnv + 1)     wnv, zeta_v, D
//   first_order_delay     K e^{-sD} / (1 + s/p)                             p, D
//   real_pole_pair        K / ((1 + s/p1)(1 + s/p2))                        p1 <= p2
//   real_pole_pair_delay  K e^{-sD} / ((1 + s/p1)(1 + s/p2))                p1 <= p2, D
// Start values come from a delay scan (models without delay: D = 0) with weighted linear least
// squares for e^{-jwD}/X = c0 + c1 jw - c2 w^2 (c0 = 1/K), then Ceres refines all parameters.
//
// Criterion: BIC = chi^2 + k ln n (Schwarz 1978), chi^2 = 2 cost = sum |r_k|^2 over n = 2 x lines
// real residuals, each the complex misfit over the line's coherence-based 1σ (Bendat & Piersol
// eq. 9.90), so chi^2 is -2 ln L up to a constant; k counts the free parameters (K included when
// free). The lowest BIC is chosen; the second-order model wins ties (it is listed first). BIC rather
// than AIC: with hundreds of lines AIC's 2k penalty lets an extra parameter in for a chi^2 drop
// of 2, BIC asks for ln n ≈ 5-6.
//
// Identifiability of the second-order fit (warnings, each naming the parameter and why):
//   wnv    not identified if the band's top w_top < wnv/3 (below wnv/3 the lag differs from the
//          first-order 1/(1 + 2 zeta_v s/wnv) by less than (w/wnv)^2 ≈ 11 % in |V|, so the
//          curvature that separates wnv from zeta_v is not seen), or the fit is overdamped
//          (zeta_v > 1) with its upper real pole wnv (zeta_v + sqrt(zeta_v^2 - 1)) above w_top (a real
//          pole or a resonance beyond the band look alike inside it), or its relative 1σ exceeds
//          kMaximumRelativeSigma, or the Jacobian is rank deficient (no covariance).
//   zeta_v not identified if wnv is not (only the product 2 zeta_v/wnv is then constrained), or its
//          relative 1σ exceeds kMaximumRelativeSigma.
// The chosen model's own parameters get the same 1σ test.

#include <Eigen/Dense>
#include <cstddef>
#include <string>
#include <vector>

#include "ident/frequency/frf.h"
#include "ident/frequency/frf_fit.h"

namespace hydroid::frequency {

/// A parameter whose 1σ exceeds this fraction of its value is reported as not identified.
inline constexpr double kMaximumRelativeSigma = 0.3;
/// wnv is not identified when the band ends below wnv / kIdentifiableCornerFactor.
inline constexpr double kIdentifiableCornerFactor = 3.0;

enum class ValveModel { kSecondOrderDelay, kFirstOrderDelay, kRealPolePair, kRealPolePairDelay };

/// "second_order_delay", "first_order_delay", "real_pole_pair", "real_pole_pair_delay".
const char* valve_model_name(ValveModel model);
/// Transfer function in words, e.g. "K e^{-sD} / (1 + s/p)".
const char* valve_model_formula(ValveModel model);

/// One candidate fitted to x/u.
struct ValveModelFit {
  ValveModel model = ValveModel::kSecondOrderDelay;
  bool ok = false;
  std::string reason;
  bool free_gain = false;
  /// Parameter names (models/linear tables: valve.natural_frequency, valve.pole_1, valve.delay,
  /// valve.dc_gain, ...), the gain last when free.
  std::vector<std::string> names;
  std::vector<double> start;  ///< delay scan + linear LS answer
  std::vector<double> value;  ///< Ceres refinement
  std::vector<double> sigma;  ///< 1σ of `value` (ceres::Covariance); all 0 if rank deficient
  Eigen::MatrixXd covariance;  ///< of `value` (names' order); zero if rank deficient
  bool covariance_ok = false;
  /// Why there is no covariance: the near-null directions of the Jacobian at the estimate
  /// (quality::describe), "" when covariance_ok.
  std::string rank_deficiency;
  double start_cost = 0.0, cost = 0.0;  ///< 0.5 sum |r_k|^2
  ResponseError start_error, error;
  std::size_t lines = 0;
  double criterion = 0.0;  ///< BIC (set by select_valve_model)

  /// Value of `name` (gain: 1 when fixed; delay: 0 for real_pole_pair). Asserts the name exists.
  double value_of(const std::string& name) const;
  /// The refined response at w [rad/s].
  std::complex<double> response(double w) const;
};

/// The candidates, the choice and the identifiability warnings.
struct ValveSelection {
  bool ok = false;
  std::string reason;
  std::vector<ValveModelFit> candidates;  ///< in ValveModel order; second order first
  std::size_t chosen = 0;                 ///< index into candidates
  std::string why;                        ///< the criterion's verdict in words
  std::vector<std::string> warnings;      ///< parameters the band does not constrain, and why
  std::size_t residuals = 0;              ///< n of the criterion (2 x lines)
  double band_top = 0.0;                  ///< highest fitted line [rad/s]

  const ValveModelFit& chosen_fit() const { return candidates[chosen]; }
};

/// Fits every candidate on the lines fit_valve would use, chooses by BIC and checks the
/// second-order fit's identifiability. ok == false only if the second-order fit itself fails.
ValveSelection select_valve_model(const Frf& x_over_u, const FitOptions& options = {});

namespace detail {
struct Line;
/// One candidate on already selected lines (fit_valve uses the second-order one).
ValveModelFit fit_valve_model(const std::vector<Line>& lines, ValveModel model, bool free_gain,
                              const FitOptions& options);
}  // namespace detail

}  // namespace hydroid::frequency
