#include "ident/control/boom_step.h"

#include <cmath>

#include "ident/systems/builtin_system_templates.h"
#include "models/system/rk4.h"
#include "models/systems/boom.h"

namespace hydroid {

std::string BoomStepOptions::Validate() const {
  if (!std::isfinite(from) || !std::isfinite(to)) return "step angles must be finite";
  if (!(t_step >= 0.0)) return "t_step must be >= 0";
  if (!(duration > t_step)) return "duration must exceed t_step";
  if (!(sample_period > 0.0 && sample_period < duration)) return "sample_period must be in (0, duration)";
  if (!(integrator_step > 0.0 && integrator_step <= sample_period)) return "integrator_step must be in (0, sample_period]";
  if (!std::isfinite(supply_pressure) || !std::isfinite(tank_pressure) || !(supply_pressure > tank_pressure))
    return "supply pressure must exceed tank pressure";
  return "";
}

bool simulate_boom_step(const std::vector<double>& params, const EffectSet& effects, double gain,
                        const BoomStepOptions& options, std::vector<double>* t, std::vector<double>* theta,
                        std::string* message) {
  const SystemDeclaration& d = BoomSystem::declaration();
  const std::string invalid = options.Validate();
  if (!invalid.empty() || params.size() != d.parameters.size()) {
    if (message != nullptr) *message = invalid.empty() ? "parameter vector does not match the boom declaration" : invalid;
    return false;
  }
  const int n = static_cast<int>(std::lround(options.duration / options.sample_period));
  std::vector<double> time(n + 1), ref(n + 1);
  for (int k = 0; k <= n; ++k) {
    time[k] = k * options.sample_period;
    // The reference steps between two samples (linear interpolation over one sample period).
    ref[k] = time[k] < options.t_step ? options.from : options.to;
  }
  InputTable table({"u", "theta_ref", "pS", "pT"}, time,
                   {{0.0}, ref, {options.supply_pressure}, {options.tank_pressure}});
  const std::string problem = table.Finalize();
  if (!problem.empty()) {
    if (message != nullptr) *message = problem;
    return false;
  }
  std::vector<double> p = params;
  p[d.parameter_index("controller.proportional_gain")] = gain;
  const BoomSystem system(effects, "closed_loop");
  Rk4Options rk4;
  rk4.max_step = options.integrator_step;
  Trajectory<double> out;
  const SimulationStatus status = simulate_rk4(system, p.data(), InputSource<double>(table), time, rk4, &out);
  *t = out.time;
  *theta = out.output_signal(d.output_index("theta"));
  if (!status.ok && message != nullptr) *message = status.message;
  return status.ok;
}

}  // namespace hydroid
