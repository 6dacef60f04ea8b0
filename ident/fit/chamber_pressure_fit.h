#pragma once
// Leakage, bleed, valve null leakage and effective bulk modulus from chamber-pressure time data
// (model "chamber_pressure"): hold phases, closed-chamber pressure build-up, slow motions.
//
// Output error on the chamber pressures: states pA, pB integrated with the fixed-step Jet RK4 of
// models/system/rk4.h (one simulation per experiment and signal per evaluation) through the
// cylinder header's pressure law, driven by the recorded piston motion y, v and by the chamber flows:
//   "cylinder": "symmetric"     models/cylinder/symmetric_cylinder.h (paper eqs. (1)-(6)): B, Cl, Cb;
//                               y is yc (0 at mid-stroke); qA flows into side 1, qB into side 2.
//   "cylinder": "differential"  models/cylinder/differential_cylinder.h: B, C_L; y from the
//                               retracted stop; qA, qB into chambers A, B.
//   "flows": "closed"           qA = qB = 0 (ports blocked);
//            "measured"         recorded qA, qB;
//            "valve"            the 4/3 valve of models/valve/directional_valve.h at the recorded spool
//                               position x with pS (recorded), pT (recorded or 0) and the SIMULATED
//                               chamber pressures: its null-leakage openings L_ij become parameters
//                               (hold phases with the spool at null identify them).
// Parameters: the cylinder's table, then (flows "valve") the valve's 8 flow-path rows, then
// "initial_pA", "initial_pB" [Pa] (free by default, started at the first samples), so sensor noise
// at t0 does not bias the fit. Signals "pA", "pB" (y > 0 moves the piston towards side B);
// residual r_k = w/sigma (p_meas - p_sim). Options also: "max_step" [s] (RK4 step, default one step
// per sample interval).

#include <memory>

#include "ident/fit/fit_model.h"

namespace hydroid::fit {

std::unique_ptr<FitModel> make_chamber_pressure_model(const nlohmann::json& options, const JsonDocument& locator,
                                                      const std::string& options_pointer);

}  // namespace hydroid::fit
