#include "ident/report/html_report.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/report/gnuplot_process.h"
#include "ident/report/html_page.h"
#include "ident/report/report_sections.h"

namespace hydroid {
namespace fs = std::filesystem;
namespace {

using report_detail::Plot;

void write_text(const fs::path& path, const std::string& contents, const std::string& report_dir) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.flush();
  if (!out) {
    throw InputError({report_dir, 0, 0}, "cannot write report file '" + path.string() + "': " + std::strerror(errno));
  }
}

std::string strip_trailing_slashes(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  return path;
}

}  // namespace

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

  report_detail::PageSections sections(data, options);
  const std::string body = sections.body();
  std::vector<Plot>& plots = sections.plots().plots();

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
      write_text(temporary / "data" / (plot.stem + ".gp"), report_detail::script(plot), dir);
      all << "load \"data/" << plot.stem << ".gp\"\n";
    }
    write_text(temporary / "data" / "plots.gp", all.str(), dir);

    // Draw, one gnuplot run per plot so one failing plot costs only itself.
    const std::string program = report_detail::find_program(options.gnuplot);
    const std::string log = (temporary / "data" / "gnuplot.log").string();
    if (plots.empty()) {
      result.plots_drawn = true;
    } else if (options.gnuplot.empty()) {
      sections.warn("plots not drawn: no gnuplot configured; the page shows tables only");
    } else if (program.empty()) {
      sections.warn("plots not drawn: gnuplot not found ('" + options.gnuplot +
                    "'); the page shows tables only (install gnuplot, e.g. Debian package gnuplot-nox, then run "
                    "'gnuplot data/plots.gp' in the report directory)");
    } else {
      const report_detail::DrawOutcome drawn = report_detail::draw_plots(plots, program, temporary.string(), log);
      result.plots_drawn = drawn.failed == 0;
      if (drawn.failed > 0) {
        sections.warn(std::to_string(drawn.failed) + " of " + std::to_string(plots.size()) +
                      " plots could not be drawn by gnuplot, first: " + drawn.first_failure + "; gnuplot said: " +
                      drawn.log_tail);
      }
    }

    // The page: placeholders become figures.
    std::string page_body = body;
    result.images = report_detail::insert_figures(page_body, plots);
    write_text(temporary / "index.html", report_detail::page_html(data, sections.warnings(), page_body), dir);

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
  result.warnings = sections.warnings();
  if (options.warnings != nullptr) {
    for (const std::string& w : result.warnings) *options.warnings << "hydroid: warning: report " << dir << ": " << w << "\n";
  }
  return result;
}

}  // namespace hydroid
