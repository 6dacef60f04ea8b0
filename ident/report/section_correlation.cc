// The "Residual correlation" section: a table of each residual's auto- and cross-correlation
// against its confidence band, and one impulse plot each.
#include "ident/report/report_sections.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ident/core/number_text.h"
#include "ident/report/html_text.h"

namespace hydroid::report_detail {
namespace {

double band_confidence_percent(double z) { return 100.0 * std::erf(z / std::sqrt(2.0)); }

}  // namespace

std::string PageSections::correlations() {
  if (data_.correlations.empty()) return "";
  std::ostringstream html;
  const double confidence = band_confidence_percent(data_.correlations.front().band_z);
  html << "<p>Normalised autocorrelation of each residual and its cross-correlation with the inputs. For a "
          "model that has captured the dynamics, the values at lags k &ne; 0 stay inside the "
       << table_fixed(confidence, 0)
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
         << c.samples << "</td><td class=\"num\">&plusmn;" << table_fixed(band, 4)
         << "</td><td class=\"num\">" << table_fixed(max_abs, 3) << "</td><td class=\"num"
         << (outside * 20 > std::max(counted, 1) ? " flag" : "") << "\">" << outside << " of " << counted
         << "</td></tr>\n";
    figures.push_back(correlation_plot(c, band));
  }
  html << "</table>\n<div class=\"grid\">\n";
  for (const std::string& f : figures) html << f;
  html << "</div>\n";
  return html.str();
}

std::string PageSections::correlation_plot(const CorrelationPlot& c, double band) {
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
                                        ? "lag k [samples] (1 sample = " + table_number(c.sample_period * 1e3, 4) + " ms)"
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

}  // namespace hydroid::report_detail
