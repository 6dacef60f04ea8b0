#pragma once
// Friction from the force balance of the piston (model "friction_force_balance").
//
//   m a = F_h - F_f(v) - F_load - F_0      =>      F_f,meas = F_h - m a - F_load - F_0  vs  F_f(v)
//
// with F_f the Stribeck map of models/friction/friction.h (symmetric, or asymmetric with separate
// extension/retraction coefficients), F_h the measured actuator force "F" or, when absent,
// pA·A_A - pB·A_B from the chamber pressures and the (normally fixed) piston areas, m the moving
// mass (optional, free or fixed; a = recorded "a" or the central difference of v), F_load an
// optional recorded load "F_load" and F_0 a constant force offset (sensor offset, gravity).
// One residual per sample: r_k = w/sigma · (F_f,meas(t_k) - F_f(v_k)), signal "friction_force".
//
// F_f is the full Stribeck map, or with "stribeck": false F_c s(v) + b v (no static_force,
// stribeck_velocity parameters). Samples with |v| < minimum_speed are left out. The quality rows also
// carry the relative error ||tau - tau_hat|| / ||tau|| with tau = F_h (docs/fit.md, friction).
//
// Options: {"variant": "symmetric" | "asymmetric", "stribeck": true | false,
//           "regularisation_velocity": eps [m/s] (default 1e-3 max|v| of the estimation data, >= 1e-6),
//           "minimum_speed": 0 [m/s]}.

#include <memory>

#include "ident/fit/fit_model.h"

namespace hydroid::fit {

std::unique_ptr<FitModel> make_friction_force_balance(const nlohmann::json& options, const JsonDocument& locator,
                                                      const std::string& options_pointer);

}  // namespace hydroid::fit
