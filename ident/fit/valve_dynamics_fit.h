#pragma once
// Valve spool dynamics from spool position against command (model "valve_dynamics"):
// natural frequency, damping ratio, pure delay and (optionally) slew-rate limit of
// models/valve/valve_dynamics.h (paper eqs. (16)-(17), Fig. 7; the report's 4/3 valve table by
// default).
//
// Output error: one simulation per experiment and Ceres evaluation, with the fixed-step RK4 of
// models/system/rk4.h templated on the Jet (every sample's derivative with respect to every
// parameter comes from the same run; no finite-difference re-simulation). Residual per sample
//     r_k = w/sigma (x_meas(t_k) - x_sim(t_k)),   signal "x", input "u".
// The delay D enters as u(t - D) through the linearly interpolated input. Because the sampled cost
// is only piecewise smooth in D, D is a profiled parameter: the engine minimises over the other
// parameters on a coarse grid of D over its bounds, then on a fine grid around the best and at the
// vertex of the parabola through the best three points; the profile is reported.
// Initial state: at rest at the command, x(t0) = u(t0 - D), v = 0.
//
// Options: {"table": "report" | "paper" (parameter defaults and bounds),
//           "slew_rate_limit": bool (default: false for "report", true for "paper"),
//           "spool_saturation": bool (default true),
//           "max_step": RK4 step [s] (default 0 = one step per sample interval)}.

#include <memory>

#include "ident/fit/fit_model.h"

namespace hydroid::fit {

std::unique_ptr<FitModel> make_valve_dynamics_model(const nlohmann::json& options, const JsonDocument& locator,
                                                    const std::string& options_pointer);

}  // namespace hydroid::fit
