#include "ident/report/from_frequency_fit.h"

#include <utility>

namespace hydroid {

ReportData frequency_fit_report(const frequency::FrequencyFitSetup& s, const frequency::FrequencyFitOutcome& o,
                                const ParameterSet& set, const std::string& summary) {
  ReportData report;
  report.title = std::string("hydroid fit: frequency, ") + frequency::stage_name(s.stage) + " stage";
  report.kind = ReportKind::kFrequency;
  report.summary = summary;
  report.parameters = set.parameters;
  FrfComparison c;
  c.name = s.output + "/" + s.input + " (" + frequency::what_is_fitted(s.stage) + ")";
  c.experiment = s.experiment_path;
  c.input = s.input;
  c.output = s.output;
  if (!s.input_unit.empty() || !s.output_unit.empty())
    c.unit = (s.output_unit.empty() ? "?" : s.output_unit) + "/" + (s.input_unit.empty() ? "?" : s.input_unit);
  c.frequency = o.frequency;
  c.measured = o.measured;
  c.coherence = o.coherence;
  c.model = o.model;
  report.frequency_responses.push_back(std::move(c));
  report.provenance.datasets = set.datasets;
  report.provenance.configuration = set.fit_configuration;
  return report;
}

}  // namespace hydroid
