#pragma once
// A report directory that a person opens in a browser, offline:
//
//   DIR/index.html      the page: tables, findings, provenance, <img> of every plot; no scripts,
//                       no external fonts or styles, every link relative (the directory can be moved)
//   DIR/img/*.png       plots drawn by gnuplot (pngcairo)
//   DIR/data/*.dat      the plotted numbers (display units, decimated), one file per plot
//   DIR/data/plots.gp   the gnuplot script; `cd DIR && gnuplot data/plots.gp` redraws img/
//   DIR/data/gnuplot.log gnuplot's messages
//
// The directory is built as DIR.tmp-<pid> beside DIR and renamed into place when complete, so a
// failed run leaves no half-written DIR. An existing DIR is refused unless `force` (then replaced),
// as for files (ident/io/output_file.h).
//
// Without gnuplot (not installed, or ReportOptions::gnuplot names a missing program) the report is
// still written with its tables, data files and script, a visible warning at the top of the page
// and the same warning on `warnings` (stderr by default).

#include <cstddef>
#include <iostream>
#include <string>
#include <vector>

#include "ident/report/report_data.h"

namespace hydroid {

struct ReportOptions {
  /// gnuplot executable: a path, or a name looked up in PATH. Empty = do not draw (tables only).
  std::string gnuplot = "gnuplot";
  /// Replace an existing report directory.
  bool force = false;
  /// Min/max envelope buckets per time-series curve (ident/report/decimate.h); > 0.
  std::size_t plot_buckets = 2000;
  /// Scatter points drawn per diagnostic before thinning; > 0.
  std::size_t max_scatter_points = 20000;
  /// Width of the wide plots [pixels]; small plots are half as wide. >= 320.
  int image_width = 960;
  /// Where warnings are printed ("hydroid: warning: ..."); nullptr = nowhere.
  std::ostream* warnings = &std::cerr;

  /// Empty if valid, else what is wrong.
  std::string Validate() const;
};

struct ReportResult {
  std::string index_html;             ///< DIR/index.html
  bool plots_drawn = false;           ///< gnuplot ran and every image exists
  std::size_t images = 0;             ///< <img> elements in the page
  std::vector<std::string> warnings;  ///< also shown in the page and printed
};

/// Writes the report directory `dir` for `data`. Throws InputError if `dir` exists and !force, if
/// its parent directory does not exist, if the options are invalid, or if writing fails (naming the
/// path). A missing or failing gnuplot is not an error: it gives a warning and a tables-only page.
ReportResult write_report(const ReportData& data, const std::string& dir, const ReportOptions& options = {});

/// Throws InputError naming `dir` if it exists and !force, or if its parent directory does not exist.
/// Commands call this before any work (like check_may_write for files); write_report calls it too.
void check_report_directory(const std::string& dir, bool force);

/// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string html_escape(const std::string& text);

}  // namespace hydroid
