#pragma once
// The numbers behind the report's plots: the data/*.dat files gnuplot reads (whitespace-separated
// columns, blocks separated by two blank lines, "NaN" for a missing value) and the small vector
// steps that prepare them (display-unit scaling, residuals, ranges).

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace hydroid::report_detail {

/// Shortest text that reads back as the same double; "NaN" for non-finite (gnuplot's missing value).
std::string data_number(double v);

/// Smallest and largest finite value added; `valid` once one was.
struct Range {
  double lo = 0.0, hi = 0.0;
  bool valid = false;
  void add(double v);
};

/// Whether any entry is finite.
bool any_finite(const std::vector<double>& v);

/// v[i] / factor (SI to display unit).
std::vector<double> scaled(const std::vector<double>& v, double factor);

/// a[i] - b[i] over the shorter length.
std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b);

/// One "x y" line per sample, over the shorter length.
void write_columns(std::ostringstream& out, const std::vector<double>& x, const std::vector<double>& y);

/// One (t, y) block, decimated to `buckets` min/max buckets (ident/report/decimate.h), with a
/// comment line naming it; returns whether it was decimated.
bool write_series_block(std::ostringstream& out, const std::string& name, const std::vector<double>& t,
                        const std::vector<double>& y, std::size_t buckets);

}  // namespace hydroid::report_detail
