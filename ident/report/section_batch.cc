// The sections of a batch summary page: per parameter, the estimates of every rig over time with
// their standard errors as error bars and the fitted straight line, and the table of slopes (drift
// flagged); then the items with their status, diagnosis verdict and error.
#include "ident/report/report_sections.h"

#include <cmath>
#include <sstream>

#include "ident/report/display_unit.h"
#include "ident/report/html_text.h"

namespace hydroid::report_detail {
namespace {

// Colours of successive rigs (the report's blue, red, green, ...).
const char* series_colour(std::size_t i) {
  static const char* colours[] = {"#1f4e9c", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};
  return colours[i % (sizeof colours / sizeof colours[0])];
}

}  // namespace

std::string PageSections::trends() {
  if (data_.trends.empty()) return "";
  // Parameters in page order, each with its rigs.
  std::vector<std::string> parameters;
  std::vector<std::vector<const TrendSeries*>> groups;
  for (const TrendSeries& t : data_.trends) {
    std::size_t k = 0;
    while (k < parameters.size() && parameters[k] != t.parameter) ++k;
    if (k == parameters.size()) {
      parameters.push_back(t.parameter);
      groups.emplace_back();
    }
    groups[k].push_back(&t);
  }
  std::ostringstream html;
  html << "<table class=\"trends\" id=\"trend-table\"><tr><th>Parameter</th><th>Rig</th><th>Items</th>"
          "<th>Slope</th><th>Std. error</th><th>|slope| / s.e.</th><th>Change over the span</th><th>Unit</th>"
          "<th>Trend</th></tr>\n";
  for (const TrendSeries& t : data_.trends) {
    const DisplayUnit u = display_unit(t.unit);
    const double ratio = std::fabs(t.slope) / t.slope_standard_error;
    const double span = t.x.empty() ? 0.0 : t.x.back() - t.x.front();
    html << "<tr class=\"trend" << (t.drifting ? " drifting" : "") << "\" data-parameter=\"" << html_escape(t.parameter)
         << "\" data-rig=\"" << html_escape(t.group) << "\"><td>" << html_escape(t.parameter) << "</td><td>"
         << html_escape(t.group) << "</td><td class=\"num\">" << t.x.size() << "</td><td class=\"num\">"
         << table_number(t.slope / u.factor, 4) << " <small>per " << html_escape(t.x_unit) << "</small></td><td class=\"num\">"
         << table_number(t.slope_standard_error / u.factor, 3) << "</td><td class=\"num\">" << table_number(ratio, 3)
         << "</td><td class=\"num\">" << table_number(t.slope * span / u.factor, 4) << "</td><td>" << html_escape(u.name)
         << "</td><td>" << (t.drifting ? "<span class=\"flag\">drifting</span>" : "steady") << "</td></tr>\n";
  }
  html << "</table>\n<p class=\"meta\">Slope of the straight line through each rig's estimates, weighted by "
          "their standard errors; its standard error is scaled up by the scatter about the line where that "
          "exceeds the standard errors. &ldquo;Drifting&rdquo;: the slope is beyond the batch's drift threshold "
          "of its standard errors.</p>\n";
  for (std::size_t k = 0; k < parameters.size(); ++k) html << trend_plot(parameters[k], groups[k]);
  return html.str();
}

std::string PageSections::trend_plot(const std::string& parameter, const std::vector<const TrendSeries*>& series) {
  const DisplayUnit u = display_unit(series.front()->unit);
  Plot plot;
  plot.stem = plots_.next_stem("trend");
  plot.height = options_.image_width / 2;
  std::ostringstream dat;
  dat << "# " << parameter << " [" << u.name << "] per rig; columns: x, value, standard error, line\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const TrendSeries& t = *series[s];
    if (s > 0) dat << "\n\n";
    dat << "# rig " << t.group << "\n";
    for (std::size_t i = 0; i < t.x.size() && i < t.value.size() && i < t.standard_error.size(); ++i) {
      dat << data_number(t.x[i]) << ' ' << data_number(t.value[i] / u.factor) << ' '
          << data_number(t.standard_error[i] / u.factor) << ' '
          << data_number((t.intercept + t.slope * t.x[i]) / u.factor) << '\n';
    }
  }
  plot.data = dat.str();
  const std::string file = "\"data/" + plot.stem + ".dat\"";
  std::ostringstream gp;
  gp << "set title " << gp_string(parameter) << "\n"
     << "set xlabel " << gp_string(series.front()->x_label) << "\n"
     << "set ylabel " << gp_string(label_with_unit(parameter, u)) << "\n"
     << "set key outside right top\nset offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n"
     << "plot ";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const TrendSeries& t = *series[s];
    const std::string colour = gp_string(series_colour(s));
    gp << (s ? ", " : "") << file << " index " << s << " using 1:2:3 with yerrorbars pt 7 ps 0.8 lc rgb " << colour
       << " title " << gp_string("rig " + t.group + (t.drifting ? " (drifting)" : "")) << ", " << file << " index "
       << s << " using 1:4 with lines lw 1.5 dt " << (t.drifting ? 1 : 2) << " lc rgb " << colour << " notitle";
  }
  gp << "\n";
  plot.commands = gp.str();
  plot.alt = parameter + " per rig over time";
  std::string drifting;
  for (const TrendSeries* t : series)
    if (t->drifting) drifting += (drifting.empty() ? "" : ", ") + t->group;
  plot.caption = "<b>" + html_escape(parameter) + "</b> per rig, error bars &plusmn;1 standard error, lines the "
                 "weighted straight-line fits" +
                 (drifting.empty() ? std::string(": no rig drifts.") : "; drifting on rig " + html_escape(drifting) + ".");
  return plots_.add(std::move(plot));
}

std::string PageSections::items() {
  const TextTable& t = data_.items;
  if (t.rows.empty()) return "";
  std::ostringstream html;
  html << "<table class=\"items\" id=\"item-table\"><tr>";
  for (const std::string& h : t.header) html << "<th>" << html_escape(h) << "</th>";
  html << "</tr>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string cls = r < t.row_class.size() ? t.row_class[r] : "";
    html << "<tr" << (cls.empty() ? "" : " class=\"" + html_escape(cls) + "\"") << ">";
    for (const std::string& cell : t.rows[r]) html << "<td>" << html_escape(cell) << "</td>";
    html << "</tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

}  // namespace hydroid::report_detail
