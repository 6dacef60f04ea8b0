#include "ident/report/gnuplot_script.h"

#include <cstdio>
#include <sstream>

namespace hydroid::report_detail {

std::string PlotList::add(Plot plot) {
  plots_.push_back(std::move(plot));
  return figure_placeholder(plots_.size() - 1);
}

std::string PlotList::next_stem(const std::string& prefix) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%03d", ++counters_[prefix]);
  return prefix + "_" + buffer;
}

std::string figure_placeholder(std::size_t index) { return "<@FIGURE " + std::to_string(index) + "@>"; }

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

std::string script(const Plot& plot) { return preamble(plot) + plot.commands + "unset output\n"; }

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

}  // namespace hydroid::report_detail
