#pragma once
// gnuplot scripts of the report. Every plot is one data file, one script and one image:
//
//   data/<stem>.dat   the numbers (ident/report/plot_data.h)
//   data/<stem>.gp    preamble(plot) + plot.commands; run from the report directory
//   img/<stem>.png    what the script draws (pngcairo)
//
// The page refers to a plot by a placeholder that is replaced once gnuplot has run (an <img> if it
// was drawn, else a link to the data). Placeholders start with '<', which html_escape never leaves
// in user text.

#include <map>
#include <string>
#include <vector>

#include "ident/report/plot_data.h"

namespace hydroid::report_detail {

struct Plot {
  std::string stem;      ///< file stem: data/<stem>.dat, data/<stem>.gp, img/<stem>.png
  std::string data;      ///< contents of the data file
  std::string commands;  ///< gnuplot commands after the common preamble
  int width = 960, height = 540;  ///< image size [pixels]
  std::string alt;       ///< alt text
  std::string caption;   ///< HTML
  bool drawn = false;    ///< gnuplot ran and wrote the image
};

/// The plots of one page, in page order.
class PlotList {
 public:
  /// Adds a plot and returns its placeholder for the page (figure_placeholder of its index).
  std::string add(Plot plot);
  /// "<prefix>_001", "<prefix>_002", ... (a counter per prefix).
  std::string next_stem(const std::string& prefix);
  std::vector<Plot>& plots() { return plots_; }

 private:
  std::vector<Plot> plots_;
  std::map<std::string, int> counters_;
};

/// The placeholder of the index-th plot in the page body.
std::string figure_placeholder(std::size_t index);

/// A gnuplot double-quoted string literal (backslash escapes are processed inside "...").
std::string gp_string(const std::string& text);

/// The lines every script starts with: terminal, output file, missing value, grid and key style.
std::string preamble(const Plot& plot);

/// The whole script of data/<stem>.gp.
std::string script(const Plot& plot);

/// Common frame of the two-panel time plots: signal above, residual below, shared time axis.
std::string two_panel_commands(const std::string& title, Range t_range, const std::string& upper_plot,
                               const std::string& upper_ylabel, const std::string& lower_plot,
                               const std::string& lower_ylabel);

}  // namespace hydroid::report_detail
