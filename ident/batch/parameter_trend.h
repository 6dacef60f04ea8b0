#pragma once
// A fitted parameter over the items of one rig: a straight line value = a + b x through the
// estimates, weighted by their standard errors, and whether the slope b is beyond drift_sigma of its
// own standard error (the parameter drifts: a leakage coefficient that creeps up as a seal wears).
//
// x is the item's date in days after the rig's first date when every date of the rig reads as
// YYYY-MM-DD, else the item's position in date order (0, 1, 2, ...).
//
// Weighted least squares, w_i = 1 / s_i^2 (s_i the fit's standard error of item i):
//   b = (S Sxy - Sx Sy) / D,  D = S Sxx - Sx^2,  s_b = sqrt(S / D)
// with S = sum w, Sx = sum w x, ... . The estimates scatter more than their standard errors say when
// the model misses something or the rig changes in ways the fit does not see; s_b is then scaled by
// the Birge ratio sqrt(chi^2 / (n - 2)) where it exceeds 1, so a drift is claimed only against the
// scatter actually seen. Without standard errors (an item whose fit gave none) every w_i = 1 and s_b
// comes from the scatter alone.

#include <string>
#include <vector>

namespace hydroid::batch {

struct TrendPoint {
  std::string item;
  std::string date;             ///< as in the manifest (may be empty)
  double value = 0.0;           ///< SI
  double standard_error = 0.0;  ///< SI; 0 or non-finite = not available
};

struct ParameterTrend {
  std::string parameter;
  std::string rig;
  std::string unit;        ///< SI
  std::string x_label;     ///< "days since 2026-12-01" or "item (date order)"
  std::string x_unit;      ///< what one step of x is: "day" or "item"
  std::vector<TrendPoint> points;  ///< date order
  std::vector<double> x;   ///< per point
  bool weighted = false;   ///< every point had a standard error
  double intercept = 0.0;  ///< a [unit]
  double slope = 0.0;      ///< b [unit per x]
  double slope_standard_error = 0.0;  ///< s_b after the Birge scaling; NaN with fewer than 3 points
  double birge_ratio = 1.0;           ///< sqrt(chi^2 / (n - 2)); 1 with fewer than 3 points
  double change = 0.0;     ///< b (x_last - x_first): the change over the rig's span [unit]
  bool drifting = false;   ///< n >= 3 and |b| > drift_sigma s_b
};

/// Days since 1970-01-01 of "YYYY-MM-DD"; false when `date` is not such a (valid) date.
bool days_from_date(const std::string& date, long* days);

/// The trend of `points` (any order; sorted by date, then item name). Fewer than 3 points give no
/// slope standard error and no drift.
ParameterTrend fit_trend(std::string parameter, std::string rig, std::string unit, std::vector<TrendPoint> points,
                         double drift_sigma);

}  // namespace hydroid::batch
