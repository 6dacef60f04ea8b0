// The "Diagnostics" and "Candidate effects" sections: findings ranked by score with their scatter
// plots, and candidate effects ranked by their gain on validation data.
#include "ident/report/report_sections.h"

#include <algorithm>
#include <sstream>

#include "ident/report/display_unit.h"
#include "ident/report/decimate.h"
#include "ident/report/html_text.h"

namespace hydroid::report_detail {

std::string PageSections::diagnostics() {
  if (data_.diagnostics.empty()) return "";
  std::vector<const Diagnostic*> ranked;
  for (const Diagnostic& d : data_.diagnostics) ranked.push_back(&d);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Diagnostic* a, const Diagnostic* b) { return a->score > b->score; });
  std::ostringstream html;
  html << "<table class=\"diagnostics\"><tr><th>Diagnostic</th><th>Score</th><th>Finding</th></tr>\n";
  for (const Diagnostic* d : ranked) {
    html << "<tr><td>" << html_escape(d->name) << "</td><td class=\"num\">" << table_number(d->score, 3)
         << (d->score_name.empty() ? "" : " <small>(" + html_escape(d->score_name) + ")</small>")
         << "</td><td>" << html_escape(d->finding) << "</td></tr>\n";
  }
  html << "</table>\n";
  for (const Diagnostic* d : ranked) html << diagnostic_plot(*d);
  return html.str();
}

std::string PageSections::diagnostic_plot(const Diagnostic& d) {
  const DisplayUnit ux = display_unit(d.x_unit), uy = display_unit(d.y_unit);
  if (d.x.size() != d.y.size() || d.binned_x.size() != d.binned_y.size()) {
    warn("diagnostic '" + d.name + "': x and y differ in length; not plotted");
    return "<p class=\"noplot\">" + html_escape(d.name) + ": x and y differ in length.</p>\n";
  }
  if (!any_finite(d.y) && !any_finite(d.binned_y)) {
    return "<p class=\"noplot\">" + html_escape(d.name) + ": nothing to plot.</p>\n";
  }
  Plot plot;
  plot.stem = plots_.next_stem("diag");
  plot.height = options_.image_width / 2;
  const std::vector<std::size_t> kept = thin_scatter(d.y, options_.max_scatter_points);
  std::ostringstream dat;
  dat << "# " << d.name << "; block 0: scatter (" << kept.size() << " of " << d.y.size()
      << " points) x [" << ux.name << "], y [" << uy.name << "]; block 1: binned mean\n";
  for (std::size_t i : kept) dat << data_number(d.x[i] / ux.factor) << ' ' << data_number(d.y[i] / uy.factor) << '\n';
  dat << "\n\n# binned mean\n";
  write_columns(dat, scaled(d.binned_x, ux.factor), scaled(d.binned_y, uy.factor));
  plot.data = dat.str();
  const std::string file = "\"data/" + plot.stem + ".dat\"";
  std::ostringstream gp;
  gp << "set title " << gp_string(d.name) << "\n"
     << "set xlabel " << gp_string(label_with_unit(d.x_label, ux)) << "\n"
     << "set ylabel " << gp_string(label_with_unit(d.y_label, uy)) << "\n"
     << "set key top left\n"
     << "set xzeroaxis lt 1 lc rgb \"#777777\" dt 2\nset yzeroaxis lt 1 lc rgb \"#777777\" dt 2\n"
     << "plot ";
  std::vector<std::string> parts;
  // Dense scatters are drawn small and translucent so their density shows; sparse ones solid.
  const char* style = d.connect              ? "with linespoints lw 1.5 pt 7 ps 0.5 lc rgb \"#1f4e9c\""
                      : kept.size() > 2000 ? "with points pt 7 ps 0.3 lc rgb \"#a0506070\""
                                           : "with points pt 7 ps 0.6 lc rgb \"#40506070\"";
  if (any_finite(d.y)) {
    parts.push_back(file + " index 0 using 1:2 " + style + " title " +
                    gp_string(kept.size() < d.y.size()
                                  ? "samples (" + std::to_string(kept.size()) + " of " + std::to_string(d.y.size()) + ")"
                                  : "samples"));
  }
  if (any_finite(d.binned_y)) {
    parts.push_back(file + " index 1 using 1:2 with linespoints lw 2.5 pt 7 ps 0.8 lc rgb \"#d62728\" title \"binned mean\"");
  }
  for (std::size_t i = 0; i < parts.size(); ++i) gp << (i ? ", " : "") << parts[i];
  gp << "\n";
  plot.commands = gp.str();
  plot.alt = d.name;
  plot.caption = "<b>" + html_escape(d.name) + "</b> (score " + table_number(d.score, 3) + "): " +
                 html_escape(d.finding);
  return plots_.add(std::move(plot));
}

std::string PageSections::candidates() {
  if (data_.candidates.empty()) return "";
  std::vector<const Candidate*> ranked;
  for (const Candidate& c : data_.candidates) ranked.push_back(&c);
  std::stable_sort(ranked.begin(), ranked.end(), [](const Candidate* a, const Candidate* b) {
    return a->validation_after - a->validation_before > b->validation_after - b->validation_before;
  });
  std::ostringstream html;
  html << "<p>Candidate effects ranked by their gain on validation data (" << html_escape(data_.candidate_metric)
       << ", after &minus; before).</p>\n";
  html << "<table class=\"candidates\" id=\"candidate-table\"><tr><th>Rank</th><th>Effect</th><th>Adds</th>"
          "<th>Before</th><th>After</th><th>Gain</th><th>Statistic</th><th>Recommended</th></tr>\n";
  int rank = 0;
  for (const Candidate* c : ranked) {
    const double gain = c->validation_after - c->validation_before;
    html << "<tr class=\"candidate" << (c->recommended ? " recommended" : "") << "\" data-effect=\""
         << html_escape(c->effect) << "\"><td class=\"num\">" << ++rank << "</td><td>" << html_escape(c->effect)
         << "</td><td>" << html_escape(c->parameters) << "</td><td class=\"num\">"
         << table_fixed(c->validation_before, 2) << "</td><td class=\"num\">"
         << table_fixed(c->validation_after, 2) << "</td><td class=\"num gain\">"
         << (gain >= 0 ? "+" : "") << table_fixed(gain, 2) << "</td><td class=\"num\">"
         << table_number(c->statistic, 4)
         << (c->statistic_name.empty() ? "" : " <small>" + html_escape(c->statistic_name) + "</small>")
         << "</td><td>" << (c->recommended ? "yes" : "no") << "</td></tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

}  // namespace hydroid::report_detail
