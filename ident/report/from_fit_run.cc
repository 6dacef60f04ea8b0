#include "ident/report/from_fit_run.h"

#include <stdexcept>

#include "ident/report/from_fit.h"
#include "ident/report/from_frequency_fit.h"

namespace hydroid {

ReportData fit_run_report(const fit::FitRun& run) {
  if (const auto* engine = std::any_cast<fit::EngineFitOutcome>(&run.outcome))
    return fit_report(engine->job, engine->result, run.parameters, run.summary);
  if (const auto* stage = std::any_cast<frequency::FrequencyFitRun>(&run.outcome))
    return frequency_fit_report(stage->setup, stage->outcome, run.parameters, run.summary);
  throw std::logic_error("fit_run_report: no report adapter for this fit kind's outcome (ident/report/from_fit_run.cc)");
}

}  // namespace hydroid
