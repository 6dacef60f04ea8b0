#pragma once
// Residual diagnostics of `hydroid diagnose`: statistics of the output error e = measured - simulated
// of a fitted model that point to a missing physical effect. Each diagnostic gives a score (larger =
// stronger evidence, in units where ~3 is "noticeable" and noise alone stays below it), a finding in
// plain language, the numbers behind it, the effects it points to and, where it can, start values
// for the effect's parameters. Diagnostics only ORDER the candidate refits (diagnose.h); they never
// decide alone.
//
// Everything works on plain vectors (SI), so it is testable on synthetic residuals:
//   velocity_regression   e ~ c0 + c1 sign(v) + c2 exp(-(v/vs)^2) sign(v) + c3 v, ordinary least
//                         squares over a grid of vs; t-statistics t_k = c_k / se(c_k) with the
//                         residual variance of the regression. |t1| -> coulomb_friction (a step of
//                         2 c1 at v = 0), |t2| -> stribeck_friction, |t3| -> viscous_friction.
//                         sign(v) is smoothed as v / sqrt(v^2 + w^2), w = 2 % of max |v|.
//   lag_regression        e ~ c0 + c1 dyhat/dt: a model that runs ahead of the data by D has
//                         e(t) = y(t) - yhat(t) ~ -D dyhat/dt, so D ~ -c1 -> transport_delay; plus the
//                         lag of the peak cross-correlation between the command and the error.
//   regress_on            e ~ c0 + c1 z for a named regressor z (pressure difference pA - pB ->
//                         internal_leakage/cross_port_bleed; flow^2 q|q| -> pressure_losses; spool
//                         speed |dx/dt| -> slew_rate_limit; flow demand |q| on the supply residual ->
//                         supply_pressure_drop); score = |t1|.
//   null_band             mean square error (in sigma^2) where |x| < band (spool near null) against
//                         elsewhere -> valve_overlap, valve_null_leakage.
//   hold_drift            pressure slope of the error in hold phases (|u| small and steady for
//                         >= min_hold seconds) -> internal_leakage, valve_null_leakage.
//   spectral_peak         periodogram of e (Hann-windowed, averaged over 8 segments): the largest
//                         bin over the median bin -> hose_compliance, mount_compliance.
//
// t-statistics of an oversampled, coloured residual overstate significance by about sqrt(correlation
// length); every regression therefore divides its t by sqrt(1 + 2 sum of the first residual
// autocorrelations) (the effective-sample-size correction, Bartlett), so noise alone stays near 1.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/system/declaration.h"

namespace hydroid::diagnosis {

struct Finding {
  std::string name;                  ///< e.g. "pB error vs velocity sign"
  std::string signal;                ///< residual analysed
  double score = 0.0;                ///< evidence, ~|t| (effective-sample corrected)
  std::string score_name;            ///< what score is
  std::string text;                  ///< plain-language finding
  nlohmann::ordered_json numbers;    ///< the numbers behind it
  std::map<Effect, double> points_to;  ///< effect -> how strongly this finding points to it (same units as score)
  std::map<std::string, double> starts;  ///< parameter name -> suggested start (SI), when estimable
  // Plot material (report): residual against x, with a binned mean.
  std::string x_label, x_unit, y_unit;
  std::vector<double> x, y, binned_x, binned_y;
  bool connect = false;
};

/// Ordinary least squares with t-statistics.
struct Regression {
  std::vector<double> coefficients;
  std::vector<double> t;        ///< c_k / se_k, corrected for the effective sample size
  double residual_std = 0.0;    ///< of the regression's residual
  double r_squared = 0.0;
  double correction = 1.0;      ///< sqrt(1 + 2 sum rho_k) applied to t
  bool ok = false;
};

/// y ~ X (columns); columns must have y's length. The first column is usually a constant.
Regression least_squares(const std::vector<std::vector<double>>& columns, const std::vector<double>& y);

/// sqrt(1 + 2 sum_{k=1..K} rho_k) of x, summed while rho_k > 0.05 (K <= max_lag); >= 1.
double effective_sample_factor(const std::vector<double>& x, int max_lag = 200);

/// Mean of y in `bins` equal-count bins of x (for plots): writes bin centres (mean x) and means.
void binned_mean(const std::vector<double>& x, const std::vector<double>& y, int bins, std::vector<double>* bx,
                 std::vector<double>* by);

/// Central-difference derivative on the time grid.
std::vector<double> derivative(const std::vector<double>& t, const std::vector<double>& x);

/// Inputs to the diagnostics of one experiment.
struct DiagnosticData {
  std::string experiment;
  std::vector<double> time;
  /// Residual measured - simulated of every fitted signal (SI).
  std::map<std::string, std::vector<double>> residual;
  std::map<std::string, double> sigma;  ///< noise of each residual's signal (SI)
  /// Simulated outputs of the fitted model (every declared output: v, x, pA, pB, qA, u, pS, ...).
  std::map<std::string, std::vector<double>> simulated;
  /// The command input (u), if any.
  std::vector<double> command;
  std::map<std::string, std::string> units;  ///< SI unit per signal
};

Finding velocity_regression(const std::string& signal, const std::vector<double>& residual, double sigma,
                            const std::vector<double>& velocity);
Finding lag_regression(const std::string& signal, const std::vector<double>& time, const std::vector<double>& residual,
                       double sigma, const std::vector<double>& simulated, const std::vector<double>& command);
Finding regress_on(const std::string& name, const std::string& signal, const std::vector<double>& residual,
                   double sigma, const std::vector<double>& regressor, const std::string& regressor_label,
                   const std::string& regressor_unit, const std::map<Effect, double>& points_to);
Finding null_band(const std::string& signal, const std::vector<double>& residual, double sigma,
                  const std::vector<double>& spool, double band);
Finding hold_drift(const std::string& signal, const std::vector<double>& time, const std::vector<double>& residual,
                   double sigma, const std::vector<double>& command, double min_hold);
Finding spectral_peak(const std::string& signal, const std::vector<double>& time, const std::vector<double>& residual,
                      double sigma);

/// Every applicable diagnostic of one experiment, strongest first.
std::vector<Finding> run_diagnostics(const DiagnosticData& data);

/// Effect -> the strongest score among the findings pointing to it (weighted by the share).
std::map<Effect, double> effect_scores(const std::vector<Finding>& findings);

nlohmann::ordered_json to_json(const Finding& finding);

}  // namespace hydroid::diagnosis
