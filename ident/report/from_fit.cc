#include "ident/report/from_fit.h"

#include <utility>
#include <vector>

#include "ident/report/report_builder.h"

namespace hydroid {

ReportData fit_report(const fit::FitJob& job, const fit::FitResult& result, const ParameterSet& set,
                      const std::string& summary) {
  ReportData report;
  report.title = "hydroid fit: " + job.model->name();
  report.kind = ReportKind::kFit;
  report.summary = summary;
  report.parameters = set.parameters;
  report.correlation_names = result.free_names;
  for (Eigen::Index i = 0; i < result.correlation.rows(); ++i) {
    std::vector<double> row;
    for (Eigen::Index k = 0; k < result.correlation.cols(); ++k) row.push_back(result.correlation(i, k));
    report.correlation_matrix.push_back(row);
  }
  auto add = [&](const std::vector<Experiment>& list, ExperimentRole role) {
    for (const auto& e : list)
      for (const auto& s : job.signals) {
        const fit::SignalComparison c = job.model->compare(e, s, result.estimate);
        if (c.measured.size() != e.time.size()) continue;
        TimeSeriesComparison t;
        t.experiment = e.path;
        t.role = role;
        t.signal = s.name;
        for (const auto& ms : job.model->signals())
          if (ms.name == s.name) t.unit = ms.unit;
        t.t = e.time;
        t.measured = c.measured;
        t.simulated = c.predicted;
        std::vector<NamedSeries> inputs;
        if (!c.input_name.empty()) inputs.push_back({c.input_name, c.input});
        add_comparison(report, std::move(t), inputs);
      }
  };
  add(job.estimation, ExperimentRole::kEstimation);
  add(job.validation, ExperimentRole::kValidation);
  report.provenance.datasets = set.datasets;
  report.provenance.configuration = set.fit_configuration;
  return report;
}

}  // namespace hydroid
