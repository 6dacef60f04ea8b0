#pragma once
// One fitted signal of a fit configuration ("signals": {"pA": {"sigma": ..., "weight": ...}}): what
// the fit configuration reads and what every fit model's residuals and comparisons take.

#include <string>

namespace hydroid::fit {

struct SignalSpec {
  std::string name;
  double sigma = 1.0;   ///< sensor noise [SI unit of the signal], > 0
  double weight = 1.0;  ///< extra weight, > 0
  /// [Hz] corner of the sensor's first-order anti-alias filter ("anti_alias_cutoff"); the
  /// prediction of a model with sensor dynamics (FitModel::models_sensor_filters: whole-system
  /// fits) passes through the same filter; 0 = none.
  double anti_alias_cutoff = 0.0;
  std::string pointer;
  bool sigma_given = true;  ///< false (configuration without "sigma"): the data sidecar's "noise" when stated, else 1

  /// What a residual of this signal is multiplied by: weight / sigma.
  double residual_factor() const { return weight / sigma; }
};

}  // namespace hydroid::fit
