// The "Provenance" section: version, time, command, data files with their SHA-256 and the
// configuration that produced the result.
#include "ident/report/report_sections.h"

#include <sstream>

#include "ident/core/utc_time.h"
#include "ident/report/html_text.h"

#ifndef HYDROID_VERSION
#define HYDROID_VERSION "unknown"
#endif

namespace hydroid::report_detail {

std::string PageSections::provenance() {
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

}  // namespace hydroid::report_detail
