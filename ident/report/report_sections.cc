// The page body: navigation and the non-empty sections in the order the report kind sets.
#include "ident/report/report_sections.h"

#include <map>
#include <sstream>
#include <utility>

namespace hydroid::report_detail {
namespace {

std::string section_title(const std::string& id) {
  static const std::map<std::string, std::string> titles = {
      {"time-series", "Measured and simulated"},
      {"residual-correlation", "Residual correlation"},
      {"parameters", "Parameters"},
      {"frequency-response", "Frequency response"},
      {"diagnostics", "Diagnostics"},
      {"candidates", "Candidate effects"},
      {"before-after", "Validation before and after"},
      {"trends", "Trends per rig"},
      {"items", "Items"},
      {"provenance", "Provenance"}};
  return titles.at(id);
}

}  // namespace

PageSections::PageSections(const ReportData& data, const ReportOptions& options) : data_(data), options_(options) {}

std::string PageSections::body() {
  std::ostringstream page;
  std::vector<std::pair<std::string, std::string>> sections;  // id, html
  auto add = [&](const std::string& id, std::string html) {
    if (!html.empty()) sections.emplace_back(id, std::move(html));
  };
  switch (data_.kind) {
    case ReportKind::kBatch:
      add("trends", trends());
      add("items", items());
      add("parameters", parameters());
      break;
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

}  // namespace hydroid::report_detail
