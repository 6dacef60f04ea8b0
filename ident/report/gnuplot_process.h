#pragma once
// Running gnuplot on the report's scripts (ident/report/gnuplot_script.h), one process per plot so
// that one failing plot costs only itself. Without gnuplot the caller writes a tables-only page.

#include <cstddef>
#include <string>
#include <vector>

#include "ident/report/gnuplot_script.h"

namespace hydroid::report_detail {

/// The absolute path of the program `name` resolves to (a path with '/', else searched in PATH),
/// or "" if it is not an executable file.
std::string find_program(const std::string& name);

struct DrawOutcome {
  std::size_t failed = 0;     ///< plots without an image
  std::string first_failure;  ///< "<stem> (exit status N)" of the first
  std::string log_tail;       ///< the end of gnuplot's log when any failed
};

/// Runs `program data/<stem>.gp` in `report_dir` for every plot, its output appended to `log`, and
/// sets each plot's `drawn` (exit status 0 and a non-empty img/<stem>.png).
DrawOutcome draw_plots(std::vector<Plot>& plots, const std::string& program, const std::string& report_dir,
                       const std::string& log);

}  // namespace hydroid::report_detail
