#pragma once
// Steady-state flow fits of the 4/3 directional valve (models/valve/directional_valve.h).
//
// "nominal_flow": nominal flows Qn_PA, Qn_PB, Qn_AT, Qn_BT (and, optionally, the null-leakage
// openings) from port flows qA, qB against the port pressures. Prediction per sample with the
// header's law (report §Flow Paths):
//     Q_ij = Qn_ij · o_ij(x) · ssqrt(p_i - p_j) / sqrt(0.5 MPa),  qA = Q_PA - Q_AT,  qB = Q_PB - Q_BT,
// x = recorded spool position "x" or the option "spool_position" (constant; 1 = fully open towards
// P->A, B->T as in the report's data 4, -1 as in data 5); pT recorded or option "tank_pressure"
// [Pa, default 0]. Signals "qA", "qB"; one residual per sample.
// Options: {"spool_position": 1.0, "tank_pressure": 0.0}.
//
// "opening_table": the relative opening of ONE path over spool position, from its flow against
// spool position (report §Relative Opening: flow QA over SpoolPOS, normalised). Monotone by
// construction: the table values are cumulative sums of positive increments exp(eta_k),
//     rising paths (PA, BT):   o_k = sum_{i<=k} exp(eta_i)
//     falling paths (PB, AT):  o_k = sum_{i>=k} exp(eta_i),
// parameters "log_increment_0".."log_increment_{K-1}" (eta, bounded to [-25, 2]; exp(-25) ~ 1e-11
// stands for a flat part) and the path's nominal flow (fixed by default: Qn and the table scale are
// the same degree of freedom unless the table's largest value is pinned). The path flow is
//     Q = Qn · o(x) · ssqrt(dp) / sqrt(dpn)   (valve_path_flow of the header),
// measured as +qA (PA), -qA (AT), +qB (PB), -qB (BT): the opposite path of the same port is taken as
// closed. Between breakpoints the fit interpolates linearly (the table values enter linearly; the
// spool position is data, so the kinks cost nothing); OpeningTable interpolates the fitted values
// by monotone PCHIP, which differs from linear by second-order terms between breakpoints.
// Options: {"path": "PA", "breakpoints": [-1, -0.5, 0, 0.2, 0.4, 0.5, 0.8, 1]} (default: the
// report's breakpoints of the path), "tank_pressure" as above. Signal "path_flow".
// The fitted table values o_k are added to the parameter file as fixed "opening_k" entries.

#include <memory>

#include "ident/fit/fit_model.h"

namespace hydroid::fit {

std::unique_ptr<FitModel> make_nominal_flow_model(const nlohmann::json& options, const JsonDocument& locator,
                                                  const std::string& options_pointer);
std::unique_ptr<FitModel> make_opening_table_model(const nlohmann::json& options, const JsonDocument& locator,
                                                   const std::string& options_pointer);

}  // namespace hydroid::fit
