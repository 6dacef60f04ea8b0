#include "ident/report/html_report.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/core/utc_time.h"
#include "ident/data/units.h"
#include "ident/quality/error_metrics.h"
#include "ident/report/decimate.h"
#include "ident/report/report_builder.h"

#ifndef HYDROID_VERSION
#define HYDROID_VERSION "unknown"
#endif

namespace hydroid {
namespace fs = std::filesystem;
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Units and numbers

// Display unit of an SI unit: display value = SI value / factor. Pressures in bar, lengths in mm,
// flows in l/min, angles in deg (what hydraulics engineers read); factors from the one unit table.
struct DisplayUnit {
  std::string name;
  double factor = 1.0;
};

DisplayUnit display_unit(const std::string& si_unit) {
  static const std::map<std::string, std::string> preferred = {
      {"Pa", "bar"}, {"m", "mm"}, {"m/s", "mm/s"}, {"m^3/s", "l/min"}, {"rad", "deg"}};
  const auto it = preferred.find(si_unit);
  if (it != preferred.end()) {
    const UnitScale* unit = find_unit(it->second);
    if (unit != nullptr && unit->si_unit == si_unit) return {unit->name, unit->factor};
  }
  if (si_unit.empty() || si_unit == "1") return {"-", 1.0};
  return {si_unit, 1.0};
}

// Shortest text that reads back as the same double; "NaN" for non-finite (gnuplot's missing value).
std::string data_number(double v) {
  if (!std::isfinite(v)) return "NaN";
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return std::string(buffer.data(), result.ptr);
}

// Six significant digits for tables; "–" for non-finite.
std::string table_number(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "&ndash;";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// A gnuplot double-quoted string literal (backslash escapes are processed inside "...").
std::string gp_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string label_with_unit(const std::string& label, const DisplayUnit& unit) {
  return label + " [" + unit.name + "]";
}

struct Range {
  double lo = 0.0, hi = 0.0;
  bool valid = false;
  void add(double v) {
    if (!std::isfinite(v)) return;
    if (!valid) {
      lo = hi = v;
      valid = true;
    } else {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
};

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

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

// Two-sided confidence of a ±z band for a standard normal statistic, in percent.
double band_confidence_percent(double z) { return 100.0 * std::erf(z / std::sqrt(2.0)); }


// ---------------------------------------------------------------------------------------------
// Plots: each is one data file, one gnuplot script and one image; the page refers to it by a
// placeholder that is replaced once gnuplot has run (an <img> if it was drawn, else a link to the
// data). Placeholders start with '<', which html_escape never leaves in user text.

struct Plot {
  std::string stem;      ///< file stem: data/<stem>.dat, data/<stem>.gp, img/<stem>.png
  std::string data;      ///< contents of the data file
  std::string commands;  ///< gnuplot commands after the common preamble
  int width = 960, height = 540;
  std::string alt;       ///< alt text
  std::string caption;   ///< HTML
  bool drawn = false;
};

class PlotList {
 public:
  /// Adds a plot and returns its placeholder for the page.
  std::string add(Plot plot) {
    plots_.push_back(std::move(plot));
    return "<@FIGURE " + std::to_string(plots_.size() - 1) + "@>";
  }
  std::string next_stem(const std::string& prefix) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "%03d", ++counters_[prefix]);
    return prefix + "_" + buffer;
  }
  std::vector<Plot>& plots() { return plots_; }

 private:
  std::vector<Plot> plots_;
  std::map<std::string, int> counters_;
};

std::string preamble(const Plot& plot) {
  std::ostringstream gp;
  gp << "# hydroid report plot; run from the report directory: gnuplot data/" << plot.stem << ".gp\n"
     << "reset\n"
     << "set encoding utf8\n"
     << "set terminal pngcairo size " << plot.width << "," << plot.height
     << " font \"DejaVu Sans,10\" noenhanced linewidth 1\n"
     << "set output \"img/" << plot.stem << ".png\"\n"
     << "set datafile missing \"NaN\"\n"
     << "set grid lc rgb \"#dddddd\" lw 1\n"
     << "set border lc rgb \"#444444\"\n"
     << "set key opaque box lc rgb \"#cccccc\"\n";
  return gp.str();
}

void write_columns(std::ostringstream& out, const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) out << data_number(x[i]) << ' ' << data_number(y[i]) << '\n';
}

// Writes one decimated (t, y) block; returns whether it was decimated.
bool write_series_block(std::ostringstream& out, const std::string& name, const std::vector<double>& t,
                        const std::vector<double>& y, std::size_t buckets) {
  const DecimatedSeries d = decimate_min_max(t, y, buckets);
  out << "# " << name << ": t [s], value (" << d.t.size() << " of " << y.size() << " samples)\n";
  write_columns(out, d.t, d.y);
  out << "\n\n";
  return d.t.size() < y.size();
}

// Common frame of the two-panel time plots: signal above, residual below, shared time axis.
std::string two_panel_commands(const std::string& title, Range t_range, const std::string& upper_plot,
                               const std::string& upper_ylabel, const std::string& lower_plot,
                               const std::string& lower_ylabel) {
  std::ostringstream gp;
  gp << "set multiplot\n"
     << "set lmargin at screen 0.10\nset rmargin at screen 0.97\n";
  if (t_range.valid && t_range.hi > t_range.lo) {
    gp << "set xrange [" << data_number(t_range.lo) << ":" << data_number(t_range.hi) << "]\n";
  }
  // Title on the first row, the key on its own row below it, so neither covers the other or the data.
  gp << "set label 1 " << gp_string(title) << " at screen 0.10, screen 0.972 left font \",11\"\n"
     << "set key at screen 0.97, screen 0.955 right top horizontal samplen 3\n"
     << "set tmargin at screen 0.885\nset bmargin at screen 0.42\n"
     << "set format x \"\"\n"
     << "set ylabel " << gp_string(upper_ylabel) << "\n"
     << "plot " << upper_plot << "\n"
     << "unset label 1\n"
     << "set key inside top right horizontal\n"
     << "set tmargin at screen 0.39\nset bmargin at screen 0.10\n"
     << "set format x \"%g\"\n"
     << "set xlabel \"time t [s]\"\n"
     << "set ylabel " << gp_string(lower_ylabel) << "\n"
     << "set xzeroaxis lt 1 lc rgb \"#888888\" dt 2\n"
     << "plot " << lower_plot << "\n"
     << "unset multiplot\n";
  return gp.str();
}

// ---------------------------------------------------------------------------------------------
// HTML pieces

std::string caption_note_decimated(bool decimated, std::size_t samples, std::size_t buckets) {
  if (!decimated) return "";
  return " Long record: drawn as the min/max envelope of " + std::to_string(samples) + " samples in " +
         std::to_string(buckets) + " buckets, so every spike is kept.";
}

std::string css() {
  return R"CSS(
body{font-family:system-ui,-apple-system,"Segoe UI","DejaVu Sans",Arial,sans-serif;color:#1d1d1d;
 max-width:1020px;margin:1.5em auto;padding:0 1em;line-height:1.45;background:#fff}
h1{font-size:1.55em;margin:.2em 0}h2{font-size:1.25em;border-bottom:2px solid #c9d3e0;padding-bottom:.15em;margin-top:2em}
h3{font-size:1.05em;margin:1.4em 0 .4em}
.meta{color:#555;margin:.2em 0 1em}
nav{font-size:.92em;background:#f4f6f9;border:1px solid #dde3ea;padding:.4em .8em}nav a{margin-right:1.1em}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:.9em}
th,td{border:1px solid #cfd5dc;padding:.22em .55em;text-align:left;vertical-align:top}
th{background:#eef1f5}td.num{text-align:right;font-family:"DejaVu Sans Mono",monospace;white-space:nowrap}
td.hash{font-family:"DejaVu Sans Mono",monospace;font-size:.85em;word-break:break-all}
tr.fixed td{color:#666}tr.recommended td{background:#eaf6ea}
.flag{color:#a33;font-weight:bold}
.warning{background:#fff4d6;border:1px solid #e0a800;border-left:6px solid #e0a800;padding:.6em 1em;margin:1em 0}
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #e3e6ea}
figcaption{font-size:.88em;color:#444;margin-top:.25em}
.grid{display:flex;flex-wrap:wrap;gap:0 1em}.grid figure{flex:1 1 470px;min-width:0}
.noplot{background:#f6f6f6;border:1px dashed #bbb;padding:.5em 1em;font-size:.9em;color:#555}.grid .noplot{flex:1 1 100%}
pre.summary{max-height:none;font-size:.8em}pre{background:#f6f7f9;border:1px solid #e1e4e8;padding:.8em;overflow:auto;font-size:.82em;max-height:32em}
footer{margin-top:3em;font-size:.8em;color:#777;border-top:1px solid #ddd;padding-top:.5em}
)CSS";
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

// ---------------------------------------------------------------------------------------------

class ReportBuilder {
 public:
  ReportBuilder(const ReportData& data, const ReportOptions& options) : data_(data), options_(options) {}

  std::string body() {
    std::ostringstream page;
    std::vector<std::pair<std::string, std::string>> sections;  // id, html
    auto add = [&](const std::string& id, std::string html) {
      if (!html.empty()) sections.emplace_back(id, std::move(html));
    };
    switch (data_.kind) {
      case ReportKind::kDiagnosis:
        add("diagnostics", diagnostics());
        add("candidates", candidates());
        add("before-after", before_after());
        add("time-series", time_series());
        add("residual-correlation", correlations());
        add("parameters", parameters());
        add("frequency-response", frequency());
        break;
      case ReportKind::kFrequency:
        add("frequency-response", frequency());
        add("parameters", parameters());
        add("time-series", time_series());
        add("residual-correlation", correlations());
        add("diagnostics", diagnostics());
        add("candidates", candidates());
        add("before-after", before_after());
        break;
      case ReportKind::kFit:
        add("time-series", time_series());
        add("residual-correlation", correlations());
        add("parameters", parameters());
        add("frequency-response", frequency());
        add("diagnostics", diagnostics());
        add("candidates", candidates());
        add("before-after", before_after());
        break;
    }
    add("provenance", provenance());

    page << "<nav>";
    for (const auto& [id, html] : sections) page << "<a href=\"#" << id << "\">" << section_title(id) << "</a>";
    page << "</nav>\n";
    for (const auto& [id, html] : sections) {
      page << "<section id=\"" << id << "\">\n<h2>" << section_title(id) << "</h2>\n" << html << "</section>\n";
    }
    return page.str();
  }

  PlotList& plots() { return plots_; }

 private:
  static std::string section_title(const std::string& id) {
    static const std::map<std::string, std::string> titles = {
        {"time-series", "Measured and simulated"},
        {"residual-correlation", "Residual correlation"},
        {"parameters", "Parameters"},
        {"frequency-response", "Frequency response"},
        {"diagnostics", "Diagnostics"},
        {"candidates", "Candidate effects"},
        {"before-after", "Validation before and after"},
        {"provenance", "Provenance"}};
    return titles.at(id);
  }

  // --- measured against simulated ------------------------------------------------------------
  std::string time_series() {
    if (data_.time_series.empty()) return "";
    std::ostringstream html;
    html << "<table class=\"metrics\"><tr><th>Experiment</th><th>Role</th><th>Signal</th><th>Samples</th>"
            "<th>RMS residual</th><th>Fit [%]</th></tr>\n";
    for (const TimeSeriesComparison& c : data_.time_series) {
      const DisplayUnit unit = display_unit(c.unit);
      const quality::ErrorMetrics m = fit_metrics(c.measured, c.simulated);
      html << "<tr><td>" << html_escape(c.experiment) << "</td><td>" << to_string(c.role) << "</td><td>"
           << html_escape(c.signal) << "</td><td class=\"num\">" << m.samples << "</td><td class=\"num\">"
           << table_number(m.rmse / unit.factor, "%.4g") << " " << html_escape(unit.name)
           << "</td><td class=\"num\">" << table_number(m.fit_percent, "%.2f") << "</td></tr>\n";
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

  std::string time_series_plot(const TimeSeriesComparison& c) {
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

  // --- residual correlation --------------------------------------------------------------------
  std::string correlations() {
    if (data_.correlations.empty()) return "";
    std::ostringstream html;
    const double confidence = band_confidence_percent(data_.correlations.front().band_z);
    html << "<p>Normalised autocorrelation of each residual and its cross-correlation with the inputs. For a "
            "model that has captured the dynamics, the values at lags k &ne; 0 stay inside the "
         << table_number(confidence, "%.0f")
         << "&nbsp;% band &plusmn;z/&radic;N; about 1&nbsp;% of lags may lie outside by chance. Positive lag: "
            "residual after the input.</p>\n";
    html << "<table><tr><th>Experiment</th><th>Residual of</th><th>Against</th><th>N</th><th>Band</th>"
            "<th>max |r| (k &ne; 0)</th><th>Lags outside band</th></tr>\n";
    std::vector<std::string> figures;
    for (const CorrelationPlot& c : data_.correlations) {
      const double band = correlation_band(c);
      double max_abs = 0.0;
      int outside = 0, counted = 0;
      for (std::size_t i = 0; i < c.lags.size() && i < c.values.size(); ++i) {
        if (c.lags[i] == 0 && c.input.empty()) continue;
        ++counted;
        max_abs = std::max(max_abs, std::fabs(c.values[i]));
        if (std::fabs(c.values[i]) > band) ++outside;
      }
      html << "<tr><td>" << html_escape(c.experiment) << "</td><td>" << html_escape(c.signal) << "</td><td>"
           << (c.input.empty() ? "itself (autocorrelation)" : html_escape(c.input)) << "</td><td class=\"num\">"
           << c.samples << "</td><td class=\"num\">&plusmn;" << table_number(band, "%.4f")
           << "</td><td class=\"num\">" << table_number(max_abs, "%.3f") << "</td><td class=\"num"
           << (outside * 20 > std::max(counted, 1) ? " flag" : "") << "\">" << outside << " of " << counted
           << "</td></tr>\n";
      figures.push_back(correlation_plot(c, band));
    }
    html << "</table>\n<div class=\"grid\">\n";
    for (const std::string& f : figures) html << f;
    html << "</div>\n";
    return html.str();
  }

  std::string correlation_plot(const CorrelationPlot& c, double band) {
    const bool cross = !c.input.empty();
    Plot plot;
    plot.stem = plots_.next_stem("corr");
    plot.width = std::max(320, options_.image_width / 2);
    plot.height = plot.width * 2 / 3;
    std::ostringstream dat;
    dat << "# lag k [samples], r(k), r(k) where outside the band (else NaN); band = " << data_number(band) << "\n";
    Range y;
    y.add(-1.6 * band);
    y.add(1.6 * band);
    int k_min = 0, k_max = 0;
    for (std::size_t i = 0; i < c.lags.size() && i < c.values.size(); ++i) {
      const bool outside = std::fabs(c.values[i]) > band && (cross || c.lags[i] != 0);
      dat << c.lags[i] << ' ' << data_number(c.values[i]) << ' '
          << (outside ? data_number(c.values[i]) : "NaN") << '\n';
      y.add(c.values[i]);
      k_min = std::min(k_min, c.lags[i]);
      k_max = std::max(k_max, c.lags[i]);
    }
    plot.data = dat.str();
    const std::string name = cross ? "r_eu(k): residual of " + c.signal + " vs input " + c.input
                                   : "r_ee(k): residual of " + c.signal;
    const double margin = 0.08 * (y.hi - y.lo);
    const std::string file = "\"data/" + plot.stem + ".dat\"";
    char band_title[64];
    std::snprintf(band_title, sizeof band_title, "%.0f %% band +/-%.3g", band_confidence_percent(c.band_z), band);
    std::ostringstream gp;
    gp << "set label 1 " << gp_string(c.experiment + " - " + name) << " at screen 0.5, screen 0.965 center\n"
       << "set xrange [" << k_min - 0.5 << ":" << k_max + 0.5 << "]\n"
       << "set yrange [" << data_number(y.lo - margin) << ":" << data_number(y.hi + margin) << "]\n"
       << "set xlabel " << gp_string(c.sample_period > 0.0
                                          ? "lag k [samples] (1 sample = " + table_number(c.sample_period * 1e3, "%.4g") + " ms)"
                                          : std::string("lag k [samples]"))
       << "\n"
       << "set ylabel " << gp_string(cross ? "cross-correlation r_eu [-]" : "autocorrelation r_ee [-]") << "\n"
       << "set key at screen 0.5, screen 0.925 center top horizontal samplen 2 font \",9\"\n"
       << "set tmargin at screen 0.84\n"
       << "set xzeroaxis lt 1 lc rgb \"#888888\"\n"
       << "band = " << data_number(band) << "\n"
       << "set samples 2\n"
       << "plot " << file << " using 1:2 with impulses lw 2 lc rgb \"#1f4e9c\" title \"r(k)\", "
       << file << " using 1:3 with points pt 7 ps 0.7 lc rgb \"#d62728\" notitle, "
       << "band with lines dt 2 lw 1.5 lc rgb \"#d62728\" title " << gp_string(band_title) << ", "
       << "-band with lines dt 2 lw 1.5 lc rgb \"#d62728\" notitle\n";
    plot.commands = gp.str();
    plot.alt = name;
    plot.caption = html_escape(c.experiment) + ": " + html_escape(name) + "; red dots: outside the band.";
    return plots_.add(std::move(plot));
  }

  // --- parameters ------------------------------------------------------------------------------
  std::string parameters() {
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
             << "</td><td class=\"num\">" << (p.standard_error ? table_number(*p.standard_error, "%.3g") : "")
             << "</td><td class=\"num" << (relative > 50.0 ? " flag" : "") << "\">"
             << (std::isfinite(relative) ? table_number(relative, "%.3g") : "") << "</td><td class=\"num\">"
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

  static bool near(double value, double bound) {
    return std::fabs(value - bound) <= 1e-6 * std::max({std::fabs(value), std::fabs(bound), 1e-300});
  }

  std::string correlation_matrix() {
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
             << table_number(r, "%.3f") << "</td>";
      }
      html << "</tr>\n";
    }
    html << "</table>\n";
    return html.str();
  }

  // --- frequency response ----------------------------------------------------------------------
  std::string frequency() {
    if (data_.frequency_responses.empty()) return "";
    std::ostringstream html;
    for (const FrfComparison& frf : data_.frequency_responses) html << bode_plot(frf);
    return html.str();
  }

  // Phase in degrees, unwrapped along frequency (jumps > 180° removed).
  static std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& h) {
    std::vector<double> phase(h.size(), std::nan(""));
    double previous = std::nan("");
    double offset = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (!(std::isfinite(h[i].real()) && std::isfinite(h[i].imag())) || std::abs(h[i]) == 0.0) continue;
      double p = std::arg(h[i]) * 180.0 / kPi + offset;
      if (std::isfinite(previous)) {
        while (p - previous > 180.0) { p -= 360.0; offset -= 360.0; }
        while (p - previous < -180.0) { p += 360.0; offset += 360.0; }
      }
      phase[i] = p;
      previous = p;
    }
    return phase;
  }

  static double magnitude_db(std::complex<double> h) {
    const double a = std::abs(h);
    return a > 0.0 && std::isfinite(a) ? 20.0 * std::log10(a) : std::nan("");
  }

  std::string bode_plot(const FrfComparison& frf) {
    const std::string what = frf.experiment.empty() ? frf.name : frf.experiment + ": " + frf.name;
    const std::size_t n = frf.frequency.size();
    const bool has_model = frf.model.size() == n && n > 0;
    const bool has_coherence = frf.coherence.size() == n && n > 0;
    if (frf.measured.size() != n || n == 0) {
      warn("frequency response '" + what + "': frequency and measured differ in length or are empty; not plotted");
      return "<p class=\"noplot\">" + html_escape(what) + ": frequency and measured response differ in length.</p>\n";
    }
    std::vector<double> phase_measured = unwrapped_phase_deg(frf.measured);
    std::vector<double> phase_model = has_model ? unwrapped_phase_deg(frf.model) : std::vector<double>(n, std::nan(""));
    // Shift the model's unwrapped phase by whole turns to start near the measured phase.
    for (std::size_t i = 0; i < n && has_model; ++i) {
      if (std::isfinite(phase_measured[i]) && std::isfinite(phase_model[i])) {
        const double turns = std::round((phase_measured[i] - phase_model[i]) / 360.0);
        for (double& p : phase_model) p += 360.0 * turns;
        break;
      }
    }
    Plot plot;
    plot.stem = plots_.next_stem("bode");
    plot.height = options_.image_width * 3 / 4;
    plot.width = options_.image_width;
    std::ostringstream dat;
    dat << "# " << what << ": f [Hz], |H_meas| [dB], phase_meas [deg], coherence [-], |H_model| [dB], "
           "phase_model [deg]; H in "
        << frf.unit << "\n";
    Range f_range;
    for (std::size_t i = 0; i < n; ++i) {
      const double f = frf.frequency[i];
      if (!(f > 0.0)) continue;  // log axis
      f_range.add(f);
      dat << data_number(f) << ' ' << data_number(magnitude_db(frf.measured[i])) << ' '
          << data_number(phase_measured[i]) << ' ' << data_number(has_coherence ? frf.coherence[i] : std::nan(""))
          << ' ' << data_number(has_model ? magnitude_db(frf.model[i]) : std::nan("")) << ' '
          << data_number(phase_model[i]) << '\n';
    }
    if (!f_range.valid) {
      return "<p class=\"noplot\">" + html_escape(what) + ": no positive frequencies to plot.</p>\n";
    }
    plot.data = dat.str();
    const std::string file = "\"data/" + plot.stem + ".dat\"";
    const std::string unit = frf.unit.empty() ? "" : " re 1 " + frf.unit;
    std::ostringstream gp;
    gp << "set multiplot\nset logscale x\nset format x \"\"\n"
       << "set lmargin at screen 0.10\nset rmargin at screen 0.97\n"
       << "set xrange [" << data_number(f_range.lo) << ":" << data_number(f_range.hi) << "]\n"
       << "set label 1 " << gp_string(what) << " at screen 0.10, screen 0.975 left font \",11\"\n"
       << "set key at screen 0.97, screen 0.995 right top horizontal\n"
       << "set tmargin at screen 0.93\nset bmargin at screen 0.62\n"
       << "set ylabel " << gp_string("magnitude [dB" + unit + "]") << "\n"
       << "plot " << file << " using 1:2 with linespoints lw 1.2 pt 7 ps 0.35 lc rgb \"#1f4e9c\" title \"measured\""
       << (has_model ? ", " + file + " using 1:5 with lines lw 2 lc rgb \"#d62728\" title \"model\"" : std::string())
       << "\nunset label 1\nunset key\n"
       << "set tmargin at screen 0.60\nset bmargin at screen 0.33\n"
       << "set ylabel \"phase [deg]\"\n"
       << "plot " << file << " using 1:3 with linespoints lw 1.2 pt 7 ps 0.35 lc rgb \"#1f4e9c\" notitle"
       << (has_model ? ", " + file + " using 1:6 with lines lw 2 lc rgb \"#d62728\" notitle" : std::string()) << "\n"
       << "set tmargin at screen 0.31\nset bmargin at screen 0.08\n"
       << "set format x \"%g\"\nset xlabel \"frequency f [Hz]\"\n"
       << "set ylabel \"coherence [-]\"\nset yrange [0:1.05]\n";
    if (has_coherence) {
      gp << "plot " << file << " using 1:4 with linespoints lw 1.2 pt 7 ps 0.35 lc rgb \"#2ca02c\" notitle\n";
    } else {
      gp << "set label 2 \"no coherence estimate\" at graph 0.5, graph 0.5 center\n"
         << "plot 2 notitle\n";
    }
    gp << "unset multiplot\n";
    plot.commands = gp.str();
    plot.alt = "Bode plot of " + what;
    plot.caption = "<b>" + html_escape(what) + "</b>: measured frequency response (blue) with coherence (green)" +
                   std::string(has_model ? ", fitted model (red)." : ".") +
                   " Where the coherence is low the measured response is unreliable.";
    return plots_.add(std::move(plot));
  }

  // --- diagnosis -------------------------------------------------------------------------------
  std::string diagnostics() {
    if (data_.diagnostics.empty()) return "";
    std::vector<const Diagnostic*> ranked;
    for (const Diagnostic& d : data_.diagnostics) ranked.push_back(&d);
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const Diagnostic* a, const Diagnostic* b) { return a->score > b->score; });
    std::ostringstream html;
    html << "<table class=\"diagnostics\"><tr><th>Diagnostic</th><th>Score</th><th>Finding</th></tr>\n";
    for (const Diagnostic* d : ranked) {
      html << "<tr><td>" << html_escape(d->name) << "</td><td class=\"num\">" << table_number(d->score, "%.3g")
           << (d->score_name.empty() ? "" : " <small>(" + html_escape(d->score_name) + ")</small>")
           << "</td><td>" << html_escape(d->finding) << "</td></tr>\n";
    }
    html << "</table>\n";
    for (const Diagnostic* d : ranked) html << diagnostic_plot(*d);
    return html.str();
  }

  std::string diagnostic_plot(const Diagnostic& d) {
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
    plot.caption = "<b>" + html_escape(d.name) + "</b> (score " + table_number(d.score, "%.3g") + "): " +
                   html_escape(d.finding);
    return plots_.add(std::move(plot));
  }

  std::string candidates() {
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
           << table_number(c->validation_before, "%.2f") << "</td><td class=\"num\">"
           << table_number(c->validation_after, "%.2f") << "</td><td class=\"num gain\">"
           << (gain >= 0 ? "+" : "") << table_number(gain, "%.2f") << "</td><td class=\"num\">"
           << table_number(c->statistic, "%.4g")
           << (c->statistic_name.empty() ? "" : " <small>" + html_escape(c->statistic_name) + "</small>")
           << "</td><td>" << (c->recommended ? "yes" : "no") << "</td></tr>\n";
    }
    html << "</table>\n";
    return html.str();
  }

  std::string before_after() {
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
             << table_number(m.rmse / unit.factor, "%.4g") << " " << html_escape(unit.name)
             << "</td><td class=\"num\">" << table_number(m.fit_percent, "%.2f") << "</td></tr>\n";
      }
    }
    html << "</table>\n";
    for (const BeforeAfterComparison& c : data_.before_after) html << before_after_plot(c);
    return html.str();
  }

  std::string before_after_plot(const BeforeAfterComparison& c) {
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

  // --- provenance ------------------------------------------------------------------------------
  std::string provenance() {
    const Provenance& p = data_.provenance;
    std::ostringstream html;
    html << "<table class=\"provenance\">"
         << "<tr><th>hydroid version</th><td>"
         << html_escape(p.hydroid_version.empty() ? HYDROID_VERSION : p.hydroid_version) << "</td></tr>"
         << "<tr><th>Created</th><td>" << html_escape(p.created.empty() ? iso8601_utc_now() : p.created) << "</td></tr>";
    if (!p.command_line.empty()) {
      html << "<tr><th>Command</th><td><code>" << html_escape(p.command_line) << "</code></td></tr>";
    }
    html << "</table>\n";
    if (!p.datasets.empty()) {
      html << "<h3>Data files</h3>\n<table class=\"datasets\"><tr><th>File</th><th>SHA-256</th></tr>\n";
      for (const DatasetReference& d : p.datasets) {
        html << "<tr><td>" << html_escape(d.path) << "</td><td class=\"hash\">" << html_escape(d.sha256)
             << "</td></tr>\n";
      }
      html << "</table>\n";
    }
    html << "<h3>Configuration</h3>\n";
    if (p.configuration.is_null()) {
      html << "<p class=\"meta\">No configuration recorded.</p>\n";
    } else {
      html << "<pre class=\"configuration\">" << html_escape(p.configuration.dump(2)) << "</pre>\n";
    }
    return html.str();
  }

 public:
  void warn(const std::string& message) { warnings_.push_back(message); }
  std::vector<std::string>& warnings() { return warnings_; }

 private:
  const ReportData& data_;
  const ReportOptions& options_;
  PlotList plots_;
  std::vector<std::string> warnings_;
};

// ---------------------------------------------------------------------------------------------
// Files and gnuplot

void write_text(const fs::path& path, const std::string& contents, const std::string& report_dir) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.flush();
  if (!out) {
    throw InputError({report_dir, 0, 0}, "cannot write report file '" + path.string() + "': " + std::strerror(errno));
  }
}

// The program `name` resolves to (a path with '/', else searched in PATH), or "" if not executable.
std::string find_program(const std::string& name) {
  if (name.empty()) return "";
  // Absolute, because gnuplot is started after changing into the report directory.
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? fs::absolute(name).string() : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    struct stat info {};
    if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(candidate.c_str(), X_OK) == 0) {
      return fs::absolute(candidate).string();
    }
  }
  return "";
}

// Runs `program script` in `directory` with stdout and stderr appended to `log`; returns the exit
// status (-1 if it could not be started or was killed).
int run_gnuplot(const std::string& program, const std::string& directory, const std::string& script,
                const std::string& log) {
  // Everything the child needs is prepared before fork(): between fork() and exec() a child of a
  // multi-threaded process (Ceres, OpenMP) may only make async-signal-safe calls (no allocation).
  // The log is opened here, before the child changes directory (`log` may be relative).
  std::vector<char*> argv{const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()), nullptr};
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t child = ::fork();
  if (child == 0) {
    if (::chdir(directory.c_str()) != 0) ::_exit(126);
    if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);  // dup2 clears close-on-exec on the copies
      ::dup2(log_fd, STDERR_FILENO);
    }
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  if (log_fd >= 0) ::close(log_fd);
  if (null_fd >= 0) ::close(null_fd);
  if (child < 0) return -1;
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tail_of_file(const fs::path& path, std::size_t max_chars) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string strip_trailing_slashes(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  return path;
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

void check_report_directory(const std::string& dir_argument, bool force) {
  const std::string dir = strip_trailing_slashes(dir_argument);
  if (dir.empty()) throw InputError("report directory: empty path");
  const fs::path target(dir);
  if (!force && fs::exists(fs::symlink_status(target))) {
    throw InputError({dir, 0, 0}, "report directory exists; not overwritten (use --force to replace it)");
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(parent)) {
    throw InputError({dir, 0, 0}, "cannot write report: directory '" + parent.string() + "' does not exist");
  }
}

std::string ReportOptions::Validate() const {
  if (plot_buckets == 0) return "plot_buckets must be > 0";
  if (max_scatter_points == 0) return "max_scatter_points must be > 0";
  if (image_width < 320 || image_width > 4000) return "image_width must be in [320, 4000] pixels";
  return "";
}

ReportResult write_report(const ReportData& data, const std::string& dir_argument, const ReportOptions& options) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw InputError("report options: " + invalid);
  const std::string dir = strip_trailing_slashes(dir_argument);
  if (dir.empty()) throw InputError("report directory: empty path");
  const fs::path target(dir);
  check_report_directory(dir, options.force);

  ReportBuilder builder(data, options);
  const std::string body = builder.body();
  std::vector<Plot>& plots = builder.plots().plots();

  const fs::path temporary(dir + ".tmp-" + std::to_string(::getpid()));
  std::error_code ignored;
  fs::remove_all(temporary, ignored);
  ReportResult result;
  try {
    std::error_code error;
    fs::create_directories(temporary / "data", error);
    if (!error) fs::create_directories(temporary / "img", error);
    if (error) throw InputError({dir, 0, 0}, "cannot create report directory '" + temporary.string() + "': " + error.message());

    // Data and scripts; data/plots.gp draws them all.
    std::ostringstream all;
    all << "# Redraws every plot of this report: cd <report directory> && gnuplot data/plots.gp\n";
    for (const Plot& plot : plots) {
      write_text(temporary / "data" / (plot.stem + ".dat"), plot.data, dir);
      write_text(temporary / "data" / (plot.stem + ".gp"), preamble(plot) + plot.commands + "unset output\n", dir);
      all << "load \"data/" << plot.stem << ".gp\"\n";
    }
    write_text(temporary / "data" / "plots.gp", all.str(), dir);

    // Draw, one gnuplot run per plot so one failing plot costs only itself.
    const std::string program = find_program(options.gnuplot);
    const std::string log = (temporary / "data" / "gnuplot.log").string();
    if (plots.empty()) {
      result.plots_drawn = true;
    } else if (options.gnuplot.empty()) {
      builder.warn("plots not drawn: no gnuplot configured; the page shows tables only");
    } else if (program.empty()) {
      builder.warn("plots not drawn: gnuplot not found ('" + options.gnuplot +
                   "'); the page shows tables only (install gnuplot, e.g. Debian package gnuplot-nox, then run "
                   "'gnuplot data/plots.gp' in the report directory)");
    } else {
      std::size_t failed = 0;
      std::string first_failure;
      for (Plot& plot : plots) {
        const int status = run_gnuplot(program, temporary.string(), "data/" + plot.stem + ".gp", log);
        const fs::path image = temporary / "img" / (plot.stem + ".png");
        plot.drawn = status == 0 && fs::exists(image) && fs::file_size(image, error) > 0 && !error;
        if (!plot.drawn) {
          ++failed;
          if (first_failure.empty()) first_failure = plot.stem + " (exit status " + std::to_string(status) + ")";
        }
      }
      result.plots_drawn = failed == 0;
      if (failed > 0) {
        builder.warn(std::to_string(failed) + " of " + std::to_string(plots.size()) +
                     " plots could not be drawn by gnuplot, first: " + first_failure + "; gnuplot said: " +
                     tail_of_file(log, 400));
      }
    }

    // The page: placeholders become figures.
    std::string page_body = body;
    for (std::size_t i = 0; i < plots.size(); ++i) {
      const Plot& plot = plots[i];
      const std::string placeholder = "<@FIGURE " + std::to_string(i) + "@>";
      std::string figure;
      if (plot.drawn) {
        ++result.images;
        figure = "<figure id=\"fig-" + plot.stem + "\"><img src=\"img/" + plot.stem + ".png\" width=\"" +
                 std::to_string(plot.width) + "\" height=\"" + std::to_string(plot.height) + "\" alt=\"" +
                 html_escape(plot.alt) + "\"><figcaption>" + plot.caption + " <a href=\"data/" + plot.stem +
                 ".dat\">data</a></figcaption></figure>\n";
      } else {
        figure = "<div class=\"noplot\" id=\"fig-" + plot.stem + "\">Plot not drawn. " + plot.caption +
                 " Data: <a href=\"data/" + plot.stem + ".dat\">data/" + plot.stem + ".dat</a>, script: <a href=\"data/" +
                 plot.stem + ".gp\">data/" + plot.stem + ".gp</a>.</div>\n";
      }
      const std::size_t at = page_body.find(placeholder);
      if (at != std::string::npos) page_body.replace(at, placeholder.size(), figure);
    }

    std::ostringstream html;
    const std::string title = data.title.empty() ? std::string("hydroid ") + to_string(data.kind) + " report" : data.title;
    const char* kind_heading = data.kind == ReportKind::kDiagnosis   ? "Diagnosis report"
                               : data.kind == ReportKind::kFrequency ? "Frequency-domain fit report"
                                                                     : "Fit report";
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         << "<meta name=\"generator\" content=\"hydroid " << HYDROID_VERSION << "\">\n"
         << "<title>" << html_escape(title) << "</title>\n<style>" << css() << "</style>\n</head>\n<body>\n"
         << "<header><h1>" << html_escape(title) << "</h1>\n<p class=\"meta\">hydroid " << kind_heading << " &middot; "
         << html_escape(data.provenance.created.empty() ? iso8601_utc_now() : data.provenance.created)
         << "</p></header>\n";
    if (!builder.warnings().empty()) {
      html << "<div class=\"warning\" id=\"warnings\"><b>Warning:</b><ul>\n";
      for (const std::string& w : builder.warnings()) html << "<li>" << html_escape(w) << "</li>\n";
      html << "</ul></div>\n";
    }
    // A multi-line summary is a command's fixed-width text (tables of numbers): kept as typed.
    if (data.summary.find('\n') != std::string::npos) {
      html << "<pre class=\"summary\">" << html_escape(data.summary) << "</pre>\n";
    } else if (!data.summary.empty()) {
      html << "<p class=\"summary\">" << html_escape(data.summary) << "</p>\n";
    }
    html << page_body << "<footer>Written by hydroid " << HYDROID_VERSION
         << ". Plots drawn by gnuplot from the files in data/ (redraw: <code>gnuplot data/plots.gp</code> in this "
            "directory).</footer>\n</body>\n</html>\n";
    write_text(temporary / "index.html", html.str(), dir);

    // Into place: an existing target (force) is moved aside first and removed after the rename.
    if (fs::exists(fs::symlink_status(target))) {
      const fs::path old(dir + ".old-" + std::to_string(::getpid()));
      fs::remove_all(old, ignored);
      fs::rename(target, old, error);
      if (error) throw InputError({dir, 0, 0}, "cannot replace report directory: " + error.message());
      fs::rename(temporary, target, error);
      if (error) {
        fs::rename(old, target, ignored);
        throw InputError({dir, 0, 0}, "cannot move report into place: " + error.message());
      }
      fs::remove_all(old, ignored);
    } else {
      fs::rename(temporary, target, error);
      if (error) throw InputError({dir, 0, 0}, "cannot move report into place: " + error.message());
    }
  } catch (...) {
    fs::remove_all(temporary, ignored);
    throw;
  }

  result.index_html = (target / "index.html").string();
  result.warnings = builder.warnings();
  if (options.warnings != nullptr) {
    for (const std::string& w : result.warnings) *options.warnings << "hydroid: warning: report " << dir << ": " << w << "\n";
  }
  return result;
}

}  // namespace hydroid
