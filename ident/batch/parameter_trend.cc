#include "ident/batch/parameter_trend.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hydroid::batch {

bool days_from_date(const std::string& date, long* days) {
  int y = 0, m = 0, d = 0;
  char tail = 0;
  if (date.size() != 10 || std::sscanf(date.c_str(), "%4d-%2d-%2d%c", &y, &m, &d, &tail) != 3) return false;
  if (m < 1 || m > 12 || d < 1) return false;
  static const int month_days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (d > month_days[m - 1] + (m == 2 && leap ? 1 : 0)) return false;
  // Days from civil (proleptic Gregorian), era-based: H. Hinnant's algorithm.
  const long yy = y - (m <= 2 ? 1 : 0);
  const long era = (yy >= 0 ? yy : yy - 399) / 400;
  const long yoe = yy - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  *days = era * 146097 + doe - 719468;
  return true;
}

ParameterTrend fit_trend(std::string parameter, std::string rig, std::string unit, std::vector<TrendPoint> points,
                         double drift_sigma) {
  std::sort(points.begin(), points.end(), [](const TrendPoint& a, const TrendPoint& b) {
    return a.date != b.date ? a.date < b.date : a.item < b.item;
  });
  ParameterTrend t;
  t.parameter = std::move(parameter);
  t.rig = std::move(rig);
  t.unit = std::move(unit);
  const std::size_t n = points.size();

  std::vector<long> days(n);
  bool dated = n > 0;
  for (std::size_t i = 0; i < n && dated; ++i) dated = days_from_date(points[i].date, &days[i]);
  t.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) t.x[i] = dated ? static_cast<double>(days[i] - days[0]) : static_cast<double>(i);
  t.x_label = dated ? "days since " + points[0].date : "item (date order)";
  t.x_unit = dated ? "day" : "item";

  t.weighted = n > 0 && std::all_of(points.begin(), points.end(), [](const TrendPoint& p) {
                 return std::isfinite(p.standard_error) && p.standard_error > 0.0;
               });
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = t.weighted ? 1.0 / (points[i].standard_error * points[i].standard_error) : 1.0;
    S += w;
    Sx += w * t.x[i];
    Sy += w * points[i].value;
    Sxx += w * t.x[i] * t.x[i];
    Sxy += w * t.x[i] * points[i].value;
  }
  const double D = S * Sxx - Sx * Sx;
  t.slope_standard_error = std::numeric_limits<double>::quiet_NaN();
  if (n >= 2 && D > 0.0) {
    t.slope = (S * Sxy - Sx * Sy) / D;
    t.intercept = (Sy - t.slope * Sx) / S;
    t.change = t.slope * (t.x.back() - t.x.front());
  } else if (n > 0) {
    t.intercept = Sy / S;
  }
  if (n >= 3 && D > 0.0) {
    double chi2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double w = t.weighted ? 1.0 / (points[i].standard_error * points[i].standard_error) : 1.0;
      const double r = points[i].value - t.intercept - t.slope * t.x[i];
      chi2 += w * r * r;
    }
    const double reduced = chi2 / static_cast<double>(n - 2);
    // Unweighted: the scatter is the only error estimate (ratio = sample residual deviation).
    t.birge_ratio = t.weighted ? std::max(1.0, std::sqrt(reduced)) : std::sqrt(reduced);
    t.slope_standard_error = std::sqrt(S / D) * t.birge_ratio;
    t.drifting = std::fabs(t.slope) > drift_sigma * t.slope_standard_error;
  }
  t.points = std::move(points);
  return t;
}

}  // namespace hydroid::batch
