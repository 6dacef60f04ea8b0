// The "Measured and simulated" and "Validation before and after" sections: fit figures per signal
// and the two-panel time plots (signal above, residual below).
#include "ident/report/report_sections.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ident/quality/error_metrics.h"
#include "ident/report/display_unit.h"
#include "ident/report/html_text.h"

namespace hydroid::report_detail {
namespace {

// RMS error and fit % (ident/quality/error_metrics.h) over the samples where both measured and
// simulated are finite (a simulation that diverged part way is shown up to where it did).
quality::ErrorMetrics fit_metrics(const std::vector<double>& measured, const std::vector<double>& simulated) {
  std::vector<double> kept, residual;
  for (std::size_t i = 0; i < std::min(measured.size(), simulated.size()); ++i) {
    if (!(std::isfinite(measured[i]) && std::isfinite(simulated[i]))) continue;
    kept.push_back(measured[i]);
    residual.push_back(measured[i] - simulated[i]);
  }
  return quality::error_metrics(kept, residual);
}

std::string caption_note_decimated(bool decimated, std::size_t samples, std::size_t buckets) {
  if (!decimated) return "";
  return " Long record: drawn as the min/max envelope of " + std::to_string(samples) + " samples in " +
         std::to_string(buckets) + " buckets, so every spike is kept.";
}

}  // namespace

std::string PageSections::time_series() {
  if (data_.time_series.empty()) return "";
  std::ostringstream html;
  html << "<table class=\"metrics\"><tr><th>Experiment</th><th>Role</th><th>Signal</th><th>Samples</th>"
          "<th>RMS residual</th><th>Fit [%]</th></tr>\n";
  for (const TimeSeriesComparison& c : data_.time_series) {
    const DisplayUnit unit = display_unit(c.unit);
    const quality::ErrorMetrics m = fit_metrics(c.measured, c.simulated);
    html << "<tr><td>" << html_escape(c.experiment) << "</td><td>" << to_string(c.role) << "</td><td>"
         << html_escape(c.signal) << "</td><td class=\"num\">" << m.samples << "</td><td class=\"num\">"
         << table_number(m.rmse / unit.factor, 4) << " " << html_escape(unit.name)
         << "</td><td class=\"num\">" << table_fixed(m.fit_percent, 2) << "</td></tr>\n";
  }
  html << "</table>\n<p class=\"meta\">Fit = 100&middot;(1 &minus; &Vert;y &minus; &ycirc;&Vert; / "
          "&Vert;y &minus; mean(y)&Vert;); residual = measured &minus; simulated.</p>\n";
  for (ExperimentRole role : {ExperimentRole::kEstimation, ExperimentRole::kValidation}) {
    bool heading = false;
    for (const TimeSeriesComparison& c : data_.time_series) {
      if (c.role != role) continue;
      if (!heading) {
        html << "<h3>" << (role == ExperimentRole::kEstimation ? "Estimation data" : "Validation data")
             << "</h3>\n";
        heading = true;
      }
      html << time_series_plot(c);
    }
  }
  return html.str();
}

std::string PageSections::time_series_plot(const TimeSeriesComparison& c) {
  const DisplayUnit unit = display_unit(c.unit);
  const std::string what = c.experiment + ": " + c.signal + " (" + to_string(c.role) + ")";
  if (c.t.size() != c.measured.size() || c.t.size() != c.simulated.size()) {
    warn("time series '" + what + "': t, measured and simulated differ in length; not plotted");
    return "<p class=\"noplot\">" + html_escape(what) + ": lengths of t, measured and simulated differ.</p>\n";
  }
  if (!any_finite(c.measured) && !any_finite(c.simulated)) {
    return "<p class=\"noplot\">" + html_escape(what) + ": no finite samples to plot.</p>\n";
  }
  Plot plot;
  plot.stem = plots_.next_stem("ts");
  const std::vector<double> measured = scaled(c.measured, unit.factor);
  const std::vector<double> simulated = scaled(c.simulated, unit.factor);
  const std::vector<double> residual = difference(measured, simulated);
  std::ostringstream dat;
  dat << "# " << what << " [" << unit.name << "]; blocks: 0 measured, 1 simulated, 2 residual\n";
  bool decimated = write_series_block(dat, "measured", c.t, measured, options_.plot_buckets);
  decimated |= write_series_block(dat, "simulated", c.t, simulated, options_.plot_buckets);
  decimated |= write_series_block(dat, "residual", c.t, residual, options_.plot_buckets);
  plot.data = dat.str();
  const std::string file = "\"data/" + plot.stem + ".dat\"";
  Range t_range;
  for (double t : c.t) t_range.add(t);
  const std::string upper = file + " index 0 using 1:2 with lines lw 3 lc rgb \"#7fa7df\" title \"measured\", " +
                            file + " index 1 using 1:2 with lines lw 1.2 lc rgb \"#d62728\" title \"simulated\"";
  const std::string lower = any_finite(residual)
                                ? file + " index 2 using 1:2 with lines lw 1 lc rgb \"#333333\" title \"measured - simulated\""
                                : "0 with lines lc rgb \"#333333\" title \"no finite residual\"";
  plot.commands = two_panel_commands(what, t_range, upper, label_with_unit(c.signal, unit), lower,
                                     label_with_unit("residual", unit));
  plot.alt = "measured and simulated " + c.signal + " of " + c.experiment + " with residual";
  plot.caption = "<b>" + html_escape(c.signal) + "</b> in <i>" + html_escape(c.experiment) + "</i> (" +
                 to_string(c.role) + "): measured (light blue, wide) and simulated (red), residual below." +
                 caption_note_decimated(decimated, c.t.size(), options_.plot_buckets);
  return plots_.add(std::move(plot));
}

std::string PageSections::before_after() {
  if (data_.before_after.empty()) return "";
  std::ostringstream html;
  html << "<table class=\"metrics\"><tr><th>Experiment</th><th>Signal</th><th>Model</th><th>RMS residual</th>"
          "<th>Fit [%]</th></tr>\n";
  for (const BeforeAfterComparison& c : data_.before_after) {
    const DisplayUnit unit = display_unit(c.unit);
    for (int which = 0; which < 2; ++which) {
      const quality::ErrorMetrics m = fit_metrics(c.measured, which == 0 ? c.before : c.after);
      html << "<tr><td>" << html_escape(c.experiment) << "</td><td>" << html_escape(c.signal) << "</td><td>"
           << html_escape(which == 0 ? c.before_label : c.after_label) << "</td><td class=\"num\">"
           << table_number(m.rmse / unit.factor, 4) << " " << html_escape(unit.name)
           << "</td><td class=\"num\">" << table_fixed(m.fit_percent, 2) << "</td></tr>\n";
    }
  }
  html << "</table>\n";
  for (const BeforeAfterComparison& c : data_.before_after) html << before_after_plot(c);
  return html.str();
}

std::string PageSections::before_after_plot(const BeforeAfterComparison& c) {
  const DisplayUnit unit = display_unit(c.unit);
  const std::string what = c.experiment + ": " + c.signal + " (validation)";
  const std::size_t n = c.t.size();
  if (c.measured.size() != n || c.before.size() != n || c.after.size() != n) {
    warn("before/after '" + what + "': t, measured, before and after differ in length; not plotted");
    return "<p class=\"noplot\">" + html_escape(what) + ": lengths differ.</p>\n";
  }
  if (!any_finite(c.measured)) return "<p class=\"noplot\">" + html_escape(what) + ": no finite samples.</p>\n";
  Plot plot;
  plot.stem = plots_.next_stem("before_after");
  const std::vector<double> measured = scaled(c.measured, unit.factor);
  const std::vector<double> before = scaled(c.before, unit.factor), after = scaled(c.after, unit.factor);
  std::ostringstream dat;
  dat << "# " << what << " [" << unit.name
      << "]; blocks: 0 measured, 1 before, 2 after, 3 residual before, 4 residual after\n";
  bool decimated = write_series_block(dat, "measured", c.t, measured, options_.plot_buckets);
  decimated |= write_series_block(dat, c.before_label, c.t, before, options_.plot_buckets);
  decimated |= write_series_block(dat, c.after_label, c.t, after, options_.plot_buckets);
  decimated |= write_series_block(dat, "residual " + c.before_label, c.t, difference(measured, before), options_.plot_buckets);
  decimated |= write_series_block(dat, "residual " + c.after_label, c.t, difference(measured, after), options_.plot_buckets);
  plot.data = dat.str();
  const std::string file = "\"data/" + plot.stem + ".dat\"";
  Range t_range;
  for (double t : c.t) t_range.add(t);
  const std::string upper =
      file + " index 0 using 1:2 with lines lw 3 lc rgb \"#7fa7df\" title \"measured\", " + file +
      " index 1 using 1:2 with lines lw 1.3 lc rgb \"#ff7f0e\" dt 2 title " + gp_string(c.before_label) + ", " +
      file + " index 2 using 1:2 with lines lw 1.3 lc rgb \"#2ca02c\" title " + gp_string(c.after_label);
  const std::string lower =
      file + " index 3 using 1:2 with lines lw 1 lc rgb \"#ff7f0e\" title " + gp_string("residual " + c.before_label) +
      ", " + file + " index 4 using 1:2 with lines lw 1 lc rgb \"#2ca02c\" title " + gp_string("residual " + c.after_label);
  plot.commands = two_panel_commands(what, t_range, upper, label_with_unit(c.signal, unit), lower,
                                     label_with_unit("residual", unit));
  plot.alt = "validation " + c.signal + " before and after";
  plot.caption = "<b>" + html_escape(c.signal) + "</b> in <i>" + html_escape(c.experiment) +
                 "</i>: measured (light blue, wide), " + html_escape(c.before_label) + " (orange, dashed) and " +
                 html_escape(c.after_label) + " (green); residuals below." +
                 caption_note_decimated(decimated, n, options_.plot_buckets);
  return plots_.add(std::move(plot));
}

}  // namespace hydroid::report_detail
