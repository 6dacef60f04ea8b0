// estimate_frf on an Experiment: kept apart from frf.cc so code that works on plain vectors does
// not pull in the data loader. An FRF has no model role: its signals keep whatever unit they carry.
#include "ident/data/experiment.h"
#include "ident/frequency/frf.h"

namespace hydroid::frequency {

FrfEstimate estimate_frf(const Experiment& experiment, const std::string& input, const std::string& output,
                         const FrfOptions& options) {
  const std::string method = "frequency response (FFT needs uniform sampling)";
  experiment.require_uniform_sampling(method);
  const std::vector<double>& u = experiment.require_any_unit(input, "frf input");
  const std::vector<double>& y = experiment.require_any_unit(output, "frf output");
  return estimate_frf(u, y, experiment.sample_period, options);
}

}  // namespace hydroid::frequency
