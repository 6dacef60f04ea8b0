#pragma once
// The report's page, index.html: one self-contained file (its style sheet inline, no scripts, no
// external fonts, every link relative) around the sections' HTML (ident/report/report_sections.h).

#include <cstddef>
#include <string>
#include <vector>

#include "ident/report/gnuplot_script.h"
#include "ident/report/report_data.h"

namespace hydroid::report_detail {

/// Replaces each plot's placeholder in `body` by its <figure> (image, caption, link to its data)
/// when drawn, else by a "Plot not drawn" box linking its data and script. Returns the number of
/// images inserted.
std::size_t insert_figures(std::string& body, const std::vector<Plot>& plots);

/// index.html: head and style sheet, title, `warnings` (a visible box when any), the summary,
/// `body` and the footer.
std::string page_html(const ReportData& data, const std::vector<std::string>& warnings, const std::string& body);

}  // namespace hydroid::report_detail
