#include "ident/report/html_page.h"

#include <sstream>

#include "ident/core/utc_time.h"
#include "ident/report/html_report.h"

#ifndef HYDROID_VERSION
#define HYDROID_VERSION "unknown"
#endif

namespace hydroid::report_detail {
namespace {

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
tr.fixed td{color:#666}tr.recommended td{background:#eaf6ea}tr.failed td{background:#fbeaea}tr.skipped td{color:#555}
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

std::string figure_html(const Plot& plot) {
  if (plot.drawn) {
    return "<figure id=\"fig-" + plot.stem + "\"><img src=\"img/" + plot.stem + ".png\" width=\"" +
           std::to_string(plot.width) + "\" height=\"" + std::to_string(plot.height) + "\" alt=\"" +
           html_escape(plot.alt) + "\"><figcaption>" + plot.caption + " <a href=\"data/" + plot.stem +
           ".dat\">data</a></figcaption></figure>\n";
  }
  return "<div class=\"noplot\" id=\"fig-" + plot.stem + "\">Plot not drawn. " + plot.caption +
         " Data: <a href=\"data/" + plot.stem + ".dat\">data/" + plot.stem + ".dat</a>, script: <a href=\"data/" +
         plot.stem + ".gp\">data/" + plot.stem + ".gp</a>.</div>\n";
}

}  // namespace

std::size_t insert_figures(std::string& body, const std::vector<Plot>& plots) {
  std::size_t images = 0;
  for (std::size_t i = 0; i < plots.size(); ++i) {
    if (plots[i].drawn) ++images;
    const std::string placeholder = figure_placeholder(i);
    const std::size_t at = body.find(placeholder);
    if (at != std::string::npos) body.replace(at, placeholder.size(), figure_html(plots[i]));
  }
  return images;
}

std::string page_html(const ReportData& data, const std::vector<std::string>& warnings, const std::string& body) {
  std::ostringstream html;
  const std::string title = data.title.empty() ? std::string("hydroid ") + to_string(data.kind) + " report" : data.title;
  const char* kind_heading = data.kind == ReportKind::kDiagnosis   ? "Diagnosis report"
                             : data.kind == ReportKind::kFrequency ? "Frequency-domain fit report"
                             : data.kind == ReportKind::kBatch     ? "Batch summary"
                                                                   : "Fit report";
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<meta name=\"generator\" content=\"hydroid " << HYDROID_VERSION << "\">\n"
       << "<title>" << html_escape(title) << "</title>\n<style>" << css() << "</style>\n</head>\n<body>\n"
       << "<header><h1>" << html_escape(title) << "</h1>\n<p class=\"meta\">hydroid " << kind_heading << " &middot; "
       << html_escape(data.provenance.created.empty() ? iso8601_utc_now() : data.provenance.created)
       << "</p></header>\n";
  if (!warnings.empty()) {
    html << "<div class=\"warning\" id=\"warnings\"><b>Warning:</b><ul>\n";
    for (const std::string& w : warnings) html << "<li>" << html_escape(w) << "</li>\n";
    html << "</ul></div>\n";
  }
  // A multi-line summary is a command's fixed-width text (tables of numbers): kept as typed.
  if (data.summary.find('\n') != std::string::npos) {
    html << "<pre class=\"summary\">" << html_escape(data.summary) << "</pre>\n";
  } else if (!data.summary.empty()) {
    html << "<p class=\"summary\">" << html_escape(data.summary) << "</p>\n";
  }
  html << body << "<footer>Written by hydroid " << HYDROID_VERSION
       << ". Plots drawn by gnuplot from the files in data/ (redraw: <code>gnuplot data/plots.gp</code> in this "
          "directory).</footer>\n</body>\n</html>\n";
  return html.str();
}

}  // namespace hydroid::report_detail
