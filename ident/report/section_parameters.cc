// The "Parameters" section: values with standard errors and bounds, and the parameter correlation
// as a heat map and a coloured table.
#include "ident/report/report_sections.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ident/report/html_text.h"

namespace hydroid::report_detail {
namespace {

// Whether a value sits on its bound (to rounding).
bool near(double value, double bound) {
  return std::fabs(value - bound) <= 1e-6 * std::max({std::fabs(value), std::fabs(bound), 1e-300});
}

// Background colour of a correlation coefficient in [-1, 1]: blue (-1), white (0), red (+1).
std::string correlation_colour(double r) {
  if (!std::isfinite(r)) return "#ffffff";
  r = std::clamp(r, -1.0, 1.0);
  const std::array<double, 3> white{247, 247, 247}, blue{33, 102, 172}, red{178, 24, 43};
  const std::array<double, 3>& end = r < 0 ? blue : red;
  const double a = std::fabs(r);
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", static_cast<int>(white[0] + a * (end[0] - white[0])),
                static_cast<int>(white[1] + a * (end[1] - white[1])),
                static_cast<int>(white[2] + a * (end[2] - white[2])));
  return buffer;
}

}  // namespace

std::string PageSections::parameters() {
  if (data_.parameters.empty() && data_.correlation_names.empty()) return "";
  std::ostringstream html;
  if (!data_.parameters.empty()) {
    html << "<table class=\"parameters\" id=\"parameter-table\"><tr><th>Parameter</th><th>Value</th>"
            "<th>Unit</th><th>Std. error</th><th>Rel. s.e. [%]</th><th>Lower bound</th><th>Upper bound</th>"
            "<th>Status</th></tr>\n";
    for (const Parameter& p : data_.parameters) {
      const bool at_bound = p.free && ((p.lower && near(p.value, *p.lower)) || (p.upper && near(p.value, *p.upper)));
      const double relative =
          p.standard_error && p.value != 0.0 ? 100.0 * *p.standard_error / std::fabs(p.value) : std::nan("");
      html << "<tr class=\"param " << (p.free ? "free" : "fixed") << "\" data-name=\"" << html_escape(p.name)
           << "\"><td>" << html_escape(p.name) << "</td><td class=\"num value\" data-value=\""
           << data_number(p.value) << "\">" << table_number(p.value) << "</td><td>" << html_escape(p.unit)
           << "</td><td class=\"num\">" << (p.standard_error ? table_number(*p.standard_error, 3) : "")
           << "</td><td class=\"num" << (relative > 50.0 ? " flag" : "") << "\">"
           << (std::isfinite(relative) ? table_number(relative, 3) : "") << "</td><td class=\"num\">"
           << (p.lower ? table_number(*p.lower) : "") << "</td><td class=\"num\">"
           << (p.upper ? table_number(*p.upper) : "") << "</td><td>" << (p.free ? "free" : "fixed")
           << (at_bound ? " <span class=\"flag\">at bound</span>" : "") << "</td></tr>\n";
    }
    html << "</table>\n<p class=\"meta\">Values SI. Standard errors from the fit's covariance; a relative "
            "standard error above 50&nbsp;% (red) means the data hardly determine the parameter.</p>\n";
  }
  html << correlation_matrix();
  return html.str();
}

std::string PageSections::correlation_matrix() {
  const std::vector<std::string>& names = data_.correlation_names;
  const auto& m = data_.correlation_matrix;
  if (names.empty()) return "";
  const std::size_t n = names.size();
  bool square = m.size() == n;
  for (const auto& row : m) square = square && row.size() == n;
  if (!square) {
    warn("parameter correlation matrix is not " + std::to_string(n) + " x " + std::to_string(n) + "; not shown");
    return "<p class=\"noplot\">Correlation matrix malformed (not square with the names' size).</p>\n";
  }
  std::ostringstream html;
  html << "<h3>Parameter correlation</h3>\n";
  Plot plot;
  plot.stem = plots_.next_stem("correlation");
  plot.width = std::clamp(static_cast<int>(260 + 48 * n), 480, options_.image_width);
  plot.height = plot.width * 5 / 6;
  std::ostringstream dat, xtics;
  dat << "# parameter correlation matrix, rows and columns:";
  for (std::size_t i = 0; i < n; ++i) {
    dat << ' ' << names[i];
    xtics << (i ? ", " : "") << gp_string(names[i]) << ' ' << i;
  }
  dat << '\n';
  for (const auto& row : m) {
    for (std::size_t j = 0; j < n; ++j) dat << (j ? " " : "") << data_number(row[j]);
    dat << '\n';
  }
  plot.data = dat.str();
  const std::string file = "\"data/" + plot.stem + ".dat\"";
  std::ostringstream gp;
  gp << "unset grid\nunset key\nset tics scale 0\nset size ratio -1\n"
     << "set title \"parameter correlation\"\n"
     << "set palette defined (-1 \"#2166ac\", 0 \"#f7f7f7\", 1 \"#b2182b\")\n"
     << "set cbrange [-1:1]\nset cblabel \"correlation [-]\"\n"
     << "set xrange [-0.5:" << n - 0.5 << "]\nset yrange [" << n - 0.5 << ":-0.5]\n"
     << "set xtics (" << xtics.str() << ") rotate by 35 right\n"
     << "set ytics (" << xtics.str() << ")\n"
     << "plot " << file << " matrix with image";
  if (n <= 16) gp << ", " << file << " matrix using 1:2:(sprintf(\"%.2f\", $3)) with labels font \",9\"";
  gp << "\n";
  plot.commands = gp.str();
  plot.alt = "parameter correlation heat map";
  plot.caption = "Correlation of the estimated parameters (from the covariance): |r| near 1 means two "
                 "parameters trade off against each other.";
  html << plots_.add(std::move(plot));
  // The same numbers as a table (also the heat map when no plot can be drawn).
  html << "<table class=\"correlation\"><tr><th></th>";
  for (const std::string& name : names) html << "<th>" << html_escape(name) << "</th>";
  html << "</tr>\n";
  for (std::size_t i = 0; i < n; ++i) {
    html << "<tr><th>" << html_escape(names[i]) << "</th>";
    for (std::size_t j = 0; j < n; ++j) {
      const double r = m[i][j];
      html << "<td class=\"num" << (i != j && std::fabs(r) > 0.95 ? " flag" : "") << "\" style=\"background:"
           << correlation_colour(r) << (std::fabs(r) > 0.6 ? ";color:#fff" : "") << "\">"
           << table_fixed(r, 3) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

}  // namespace hydroid::report_detail
