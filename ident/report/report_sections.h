#pragma once
// The sections of a report page (tables and plot placeholders), built from a ReportData. One file
// per section: section_time_series.cc (measured and simulated, validation before and after),
// section_correlation.cc, section_parameters.cc, section_frequency.cc, section_diagnosis.cc
// (diagnostics, candidate effects), section_batch.cc (a batch's items and trends), section_provenance.cc; report_sections.cc orders them.
// write_report (html_report.cc) draws the plots and puts the page together (html_page.h).

#include <string>
#include <vector>

#include "ident/report/gnuplot_script.h"
#include "ident/report/html_report.h"
#include "ident/report/report_data.h"

namespace hydroid::report_detail {

class PageSections {
 public:
  PageSections(const ReportData& data, const ReportOptions& options);

  /// Navigation and every non-empty section, in the order data.kind sets; plots appear as
  /// placeholders (figure_placeholder) and are collected in plots().
  std::string body();

  PlotList& plots() { return plots_; }
  /// Problems with the data met while building (shown at the top of the page).
  void warn(const std::string& message) { warnings_.push_back(message); }
  std::vector<std::string>& warnings() { return warnings_; }

 private:
  std::string time_series();
  std::string time_series_plot(const TimeSeriesComparison& c);
  std::string before_after();
  std::string before_after_plot(const BeforeAfterComparison& c);
  std::string correlations();
  std::string correlation_plot(const CorrelationPlot& c, double band);
  std::string parameters();
  std::string correlation_matrix();
  std::string frequency();
  std::string bode_plot(const FrfComparison& frf);
  std::string diagnostics();
  std::string diagnostic_plot(const Diagnostic& d);
  std::string candidates();
  std::string provenance();
  std::string trends();
  std::string trend_plot(const std::string& parameter, const std::vector<const TrendSeries*>& series);
  std::string items();

  const ReportData& data_;
  const ReportOptions& options_;
  PlotList plots_;
  std::vector<std::string> warnings_;
};

}  // namespace hydroid::report_detail
