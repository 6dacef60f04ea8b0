#include "ident/report/plot_data.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "ident/report/decimate.h"

namespace hydroid::report_detail {

std::string data_number(double v) {
  if (!std::isfinite(v)) return "NaN";
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return std::string(buffer.data(), result.ptr);
}

void Range::add(double v) {
  if (!std::isfinite(v)) return;
  if (!valid) {
    lo = hi = v;
    valid = true;
  } else {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] / factor;
  return out;
}

std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = a[i] - b[i];
  return d;
}

void write_columns(std::ostringstream& out, const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) out << data_number(x[i]) << ' ' << data_number(y[i]) << '\n';
}

bool write_series_block(std::ostringstream& out, const std::string& name, const std::vector<double>& t,
                        const std::vector<double>& y, std::size_t buckets) {
  const DecimatedSeries d = decimate_min_max(t, y, buckets);
  out << "# " << name << ": t [s], value (" << d.t.size() << " of " << y.size() << " samples)\n";
  write_columns(out, d.t, d.y);
  out << "\n\n";
  return d.t.size() < y.size();
}

}  // namespace hydroid::report_detail
