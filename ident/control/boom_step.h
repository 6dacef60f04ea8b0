#pragma once
// Closed-loop step responses of the `boom` system (models/systems/boom.h) for controller tuning:
// the arm starts in static equilibrium at `from` (the system's consistent initial state), the
// reference steps to `to` at t_step, and the joint angle is simulated with fixed-step RK4.
// Used by `hydroid tune` (apps/commands/tune.cc) with find_critical_gain (ziegler_nichols.h).

#include <string>
#include <vector>

#include "models/system/declaration.h"

namespace hydroid {

struct BoomStepOptions {
  double from = -50.0 * 3.14159265358979323846 / 180.0;  ///< [rad] reference before the step (report: -50 deg)
  double to = -115.0 * 3.14159265358979323846 / 180.0;   ///< [rad] reference after the step (report: -115 deg)
  double t_step = 0.5;             ///< [s] time of the step
  double duration = 12.0;          ///< [s] simulated time
  double sample_period = 2e-3;     ///< [s] output sampling
  double integrator_step = 1e-4;   ///< [s] RK4 step (boom's fastest mode ~1.4e4 1/s: stable below ~1.4e-4 s)
  double supply_pressure = 20e6;   ///< [Pa] constant pS
  double tank_pressure = 0.0;      ///< [Pa] constant pT

  std::string Validate() const;  ///< "" or the problem
};

/// Simulates the step with controller.proportional_gain = gain (other values from `params`, in the
/// boom declaration's order, and `effects`). Writes the sample times and theta; returns false with
/// `message` set if the simulation diverged.
bool simulate_boom_step(const std::vector<double>& params, const EffectSet& effects, double gain,
                        const BoomStepOptions& options, std::vector<double>* t, std::vector<double>* theta,
                        std::string* message);

}  // namespace hydroid
