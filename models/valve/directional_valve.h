#pragma once
// 4/3 proportional directional control valve of the excavator-arm circuit (report §"Valve
// Modelling": valve dynamics, relative opening, flow paths; Fig. 2-6).
//
// Signal chain (report Fig. 2, 5, 6):
//
//   u --[smooth saturation |u|<=1]--[delay D]--[2nd order wn, zeta]-- x --[opening tables]-- o_PA..o_BT
//                                                                                  --[4 orifices]-- q_A, q_B
//
// The dynamics part is models/valve/valve_dynamics.h (its kReportValveDynamicsParameters table:
// D = 0.03 s, wn = 40.5 rad/s, zeta = 0.989; slew-rate limit off); this header adds the command
// saturation, the four relative openings and the four flow paths.
//
// Flow paths (report §"Flow Paths": four orifices with nominal flow Qn at the nominal pressure
// difference dpn = 0.5 MPa):
//
//   Q_ij = Qn_ij · o_ij(x) · ssqrt(p_i - p_j) / sqrt(dpn),   ssqrt(dp) = dp / (dp^2 + dp_t^2)^(1/4)
//
//   Q_PA: P -> A (p_S - p_A)    Q_BT: B -> T (p_B - p_T)     open for x > 0
//   Q_PB: P -> B (p_S - p_B)    Q_AT: A -> T (p_A - p_T)     open for x < 0
//
//   q_A = Q_PA - Q_AT  (out of valve port A, into hose A)    q_P = Q_PA + Q_PB  (from the supply)
//   q_B = Q_PB - Q_BT  (out of valve port B, into hose B)    q_T = Q_AT + Q_BT  (into the tank)
//
// Regularisation: signed_sqrt with the laminar transition pressure dp_t (default 0.1 bar = 1e4 Pa):
// linear (laminar) for |dp| << dp_t, relative error < 0.25 (dp_t/dp)^2 for |dp| >> dp_t, i.e. 1e-4 at
// the nominal 5 bar (so Q(dpn, o = 1) = 0.9999 Qn).
//
// Relative openings: the report's tables (garbled by text extraction, rebuilt here; see
// report_opening_tables()). Each table's smallest value is the null leakage (report: "Leakage is
// considered", conclusion 2: the leakage values matter for the pressure response). The leakage is a
// parameter L_ij of the model:  o_ij(x) = L_ij + (1 - L_ij) · shape_ij(x),
//   shape_ij(x) = (table_ij(x) - min table_ij) / (max table_ij - min table_ij) in [0, 1],
// so L_ij = min table_ij reproduces the report's table exactly, and the effect "valve_null_leakage"
// off sets L_ij = 0 (a closed spool is then tight, apart from the laminar signed_sqrt).
//
// Schematic (ports and positive flow directions; x > 0 connects P->A and B->T):
//
//                A (1)  q_A ^        B (2)  q_B ^
//                  |                    |
//          +-------+--------------------+-------+
//     x>0  |   P -> A            B -> T         |   (straight arrows)
//     x=0  |   closed (null leakage only)       |
//     x<0  |   P -> B            A -> T         |   (crossed arrows)
//          +-------+--------------------+-------+
//                  |                    |
//                P (3)  q_P v         T (4)  q_T ^
//
// Sign convention of the mechanism (models/mechanics/boom_mechanism.h): A is the piston (cap) side of
// the cylinder, so x > 0 extends the cylinder.

#include <array>
#include <cmath>
#include <optional>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"
#include "models/valve/opening_table.h"
#include "models/valve/series_orifice.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

/// Flow-path parameters of the 4/3 valve (SI); one row each in kDirectionalValveParameters.
template <typename T>
struct DirectionalValveParams {
  T nominal_flow_PA;  ///< Qn_PA [m^3/s], > 0; flow P->A at dpn, full opening; report §Flow Paths (value assumed)
  T nominal_flow_PB;  ///< Qn_PB [m^3/s], > 0; flow P->B at dpn, full opening; report §Flow Paths (value assumed)
  T nominal_flow_AT;  ///< Qn_AT [m^3/s], > 0; flow A->T at dpn, full opening; report §Flow Paths (value assumed)
  T nominal_flow_BT;  ///< Qn_BT [m^3/s], > 0; flow B->T at dpn, full opening; report §Flow Paths (value assumed)
  T null_leakage_PA;  ///< L_PA [-], in [0, 1); relative opening of P->A at null and below; report lookupopenPA
  T null_leakage_PB;  ///< L_PB [-], in [0, 1); relative opening of P->B at null and above; report lookupopenPB
  T null_leakage_AT;  ///< L_AT [-], in [0, 1); relative opening of A->T at null and above; report lookupopenAT
  T null_leakage_BT;  ///< L_BT [-], in [0, 1); relative opening of B->T at null and below; report lookupopenBT
};

/// dpn [Pa]: the pressure difference at which the nominal flows are given, report §Flow Paths
/// ("0.5 MPa"). A convention of the parameterisation, not a parameter: another dpn only rescales every
/// Qn by sqrt(dpn'/dpn).
inline constexpr double kValveNominalPressureDifference = 5.0e5;

/// Regularisation width (numerical, fixed, not fitted; see the header comment for the error).
struct DirectionalValveSmoothing {
  double laminar_transition_pressure = 1.0e4;  ///< dp_t [Pa]: laminar region of the paths' signed_sqrt
};

/// Parameter table. Nominal flows: the report reads them off graphs of data 4 and 5 that the text does
/// not contain; assumed 40 L/min at 5 bar per path (6.667e-4 m^3/s), which gives ~0.2 m/s extension of
/// the 100 mm bore arm cylinder at ~10 MPa valve pressure drop.
inline constexpr ParameterInfo kDirectionalValveParameters[] = {
    {"nominal_flow_PA", "Qn_PA", "m^3/s", 6.667e-4, 1e-6, 1e-2, 6.667e-4, "report §Flow Paths; value assumed",
     "nominal flow P->A at 0.5 MPa, full opening"},
    {"nominal_flow_PB", "Qn_PB", "m^3/s", 6.667e-4, 1e-6, 1e-2, 6.667e-4, "report §Flow Paths; value assumed",
     "nominal flow P->B at 0.5 MPa, full opening"},
    {"nominal_flow_AT", "Qn_AT", "m^3/s", 6.667e-4, 1e-6, 1e-2, 6.667e-4, "report §Flow Paths; value assumed",
     "nominal flow A->T at 0.5 MPa, full opening"},
    {"nominal_flow_BT", "Qn_BT", "m^3/s", 6.667e-4, 1e-6, 1e-2, 6.667e-4, "report §Flow Paths; value assumed",
     "nominal flow B->T at 0.5 MPa, full opening"},
    {"null_leakage_PA", "L_PA", "-", 5.86e-4, 0.0, 0.05, 1e-3, "report lookupopenPA (smallest value)",
     "relative opening P->A of the closed spool"},
    {"null_leakage_PB", "L_PB", "-", 5.86e-4, 0.0, 0.05, 1e-3, "report lookupopenPB (smallest value)",
     "relative opening P->B of the closed spool"},
    {"null_leakage_AT", "L_AT", "-", 1.15e-3, 0.0, 0.05, 1e-3, "report lookupopenAT (smallest value)",
     "relative opening A->T of the closed spool"},
    {"null_leakage_BT", "L_BT", "-", 1.15e-3, 0.0, 0.05, 1e-3, "report lookupopenBT (smallest value)",
     "relative opening B->T of the closed spool"},
};

template <typename T>
inline constexpr ParameterFields<DirectionalValveParams<T>, T, 8> kDirectionalValveFields = {
    HYDROID_FIELD(DirectionalValveParams<T>, nominal_flow_PA), HYDROID_FIELD(DirectionalValveParams<T>, nominal_flow_PB),
    HYDROID_FIELD(DirectionalValveParams<T>, nominal_flow_AT), HYDROID_FIELD(DirectionalValveParams<T>, nominal_flow_BT),
    HYDROID_FIELD(DirectionalValveParams<T>, null_leakage_PA), HYDROID_FIELD(DirectionalValveParams<T>, null_leakage_PB),
    HYDROID_FIELD(DirectionalValveParams<T>, null_leakage_AT), HYDROID_FIELD(DirectionalValveParams<T>, null_leakage_BT)};
static_assert(fields_match_table(kDirectionalValveFields<double>, kDirectionalValveParameters));

/// The four relative-opening tables (spool position -> opening, each monotone).
struct DirectionalValveTables {
  OpeningTable PA;  ///< rising, open for x > 0
  OpeningTable PB;  ///< falling, open for x < 0
  OpeningTable AT;  ///< falling, open for x < 0
  OpeningTable BT;  ///< rising, open for x > 0
};

/// The report's tables, rebuilt (see the comment in the implementation for every repaired entry),
/// interpolated by `interpolation` (opening_table.h: the monotone cubic, or straight lines as the
/// report's Simulink lookup tables).
inline const DirectionalValveTables& report_opening_tables(
    OpeningInterpolation interpolation = OpeningInterpolation::monotone_cubic);

/// Structural switch: the null-leakage openings L_ij (effect "valve_null_leakage").
struct DirectionalValveEffects {
  bool null_leakage = true;  ///< false: L_ij = 0, the shapes go down to a tight closure
};

/// Relative openings at spool position x.
template <typename T>
struct ValveOpenings {
  T PA, PB, AT, BT;
};

/// Flows of the valve ports [m^3/s] (directions as in the schematic) and the four path flows.
template <typename T>
struct DirectionalValveFlows {
  T q_A;   ///< out of port A into hose A
  T q_B;   ///< out of port B into hose B
  T q_P;   ///< drawn from the supply
  T q_T;   ///< returned to the tank
  T Q_PA, Q_PB, Q_AT, Q_BT;  ///< path flows, positive in the direction of their name
};

template <typename T>
DirectionalValveParams<T> directional_valve_defaults();

/// Command saturation of report Fig. 2 (before delay and 2nd-order lag): smooth clamp to [-1, 1],
/// smooth_unit_saturation of valve_dynamics.h with corner width eps (default 0.01: error <= 0.005).
template <typename T>
T valve_command_saturation(const T& u, double corner_width = 0.01);

/// Relative openings o_ij(x) = L_ij + (1 - L_ij) shape_ij(x) (L_ij = 0 if null leakage is off).
template <typename T>
ValveOpenings<T> valve_openings(const T& x, const DirectionalValveParams<T>& p, const DirectionalValveTables& tables,
                                const DirectionalValveEffects& effects = {});

/// Flow through one path: Qn · o · ssqrt(dp) / sqrt(dpn) [m^3/s].
template <typename T>
T valve_path_flow(const T& nominal_flow, const T& opening, const T& dp, const DirectionalValveSmoothing& smoothing = {});

/// All flows at spool position x and port pressures p_S (supply), p_T (tank), p_A, p_B [Pa].
template <typename T>
DirectionalValveFlows<T> directional_valve_flows(const T& x, const T& p_S, const T& p_T, const T& p_A, const T& p_B,
                                                 const DirectionalValveParams<T>& p,
                                                 const DirectionalValveTables& tables = report_opening_tables(),
                                                 const DirectionalValveEffects& effects = {},
                                                 const DirectionalValveSmoothing& smoothing = {});

/// Line restrictions in series with ports A, B (the boom's hoses) and P (its supply line)
/// [m^3/(s Pa^0.5)]; an empty one is a lossless line.
template <typename T>
struct PortRestrictions {
  std::optional<T> A, B, P;
};

/// As above with line restrictions in series with the ports; p_S, p_A, p_B are then the pressures
/// beyond them (supply, chambers). Each path and the restrictions of its ports form one orifice
/// (series_orifice.h), regularised once. Exact when one path per restriction conducts; when two do
/// (null leakage at x ~ 0) each gets its own copy of the restriction, an error of (K_path / K_line)^2
/// relative on the smaller path's flow (~1e-6 for the report's leakage openings).
template <typename T>
DirectionalValveFlows<T> directional_valve_flows(const T& x, const T& p_S, const T& p_T, const T& p_A, const T& p_B,
                                                 const DirectionalValveParams<T>& p, const PortRestrictions<T>& lines,
                                                 const DirectionalValveTables& tables = report_opening_tables(),
                                                 const DirectionalValveEffects& effects = {},
                                                 const DirectionalValveSmoothing& smoothing = {});

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

inline const DirectionalValveTables& report_opening_tables(OpeningInterpolation interpolation) {
  // Rebuilt from the report's M-script (text extraction garbled the vectors; "equal breakpoint values"
  // are genuine flat parts of the tables, the leakage floor):
  //  PA: lookupopenPA = [5.86e-4 5.86e-4 5.86e-4 0.0329 0.1003 0.1600 0.6635] "1]" over
  //      lookupspoolPA = [-1 -0.5 0 0.2 0.4 0.5 0.8 1]: the stray "1]" is the 8th value (normalised by
  //      max(QA), so the maximum must be 1). Used as printed.
  //  PB: lookupopenPB = [1 0.4951 0.1599 0.0997 0.0324 5.86e-4 5.86e-5 x8 ...] over
  //      [-1 -0.7 -0.5 -0.4 -0.2 0 0.5 1]: 8 breakpoints, so only the first 8 values belong; the
  //      repeated "5.86e-5" is read as the PA leakage 5.86e-4 (PB mirrors PA: 0.0324/0.0329,
  //      0.0997/0.1003, 0.1599/0.1600), which also keeps the table monotone.
  //  BT: lookupopenBT = [0.00115 0.00115 0.00115 0.0347 0.1102 0.2088 0.6821 (cut off) over
  //      [-1 -0.5 0 0.2 0.4 0.5 0.8 1]: the missing 8th value is 1 (normalised by min(QB)).
  //  AT: lookupopenAT = [1 0.5189 0.1990 0.1118 0.0343 0.00115 0.00115] over 8 breakpoints
  //      [-1 -0.7 -0.5 -0.4 -0.2 0 0.5 1]: the missing 8th value is the leakage floor 0.00115.
  auto make = [](OpeningInterpolation i) {
    return DirectionalValveTables{
        OpeningTable("PA", {-1.0, -0.5, 0.0, 0.2, 0.4, 0.5, 0.8, 1.0},
                     {5.86e-4, 5.86e-4, 5.86e-4, 0.0329, 0.1003, 0.1600, 0.6635, 1.0}, i),
        OpeningTable("PB", {-1.0, -0.7, -0.5, -0.4, -0.2, 0.0, 0.5, 1.0},
                     {1.0, 0.4951, 0.1599, 0.0997, 0.0324, 5.86e-4, 5.86e-4, 5.86e-4}, i),
        OpeningTable("AT", {-1.0, -0.7, -0.5, -0.4, -0.2, 0.0, 0.5, 1.0},
                     {1.0, 0.5189, 0.1990, 0.1118, 0.0343, 0.00115, 0.00115, 0.00115}, i),
        OpeningTable("BT", {-1.0, -0.5, 0.0, 0.2, 0.4, 0.5, 0.8, 1.0},
                     {0.00115, 0.00115, 0.00115, 0.0347, 0.1102, 0.2088, 0.6821, 1.0}, i),
    };
  };
  static const DirectionalValveTables cubic = make(OpeningInterpolation::monotone_cubic);
  static const DirectionalValveTables linear = make(OpeningInterpolation::linear);
  return interpolation == OpeningInterpolation::linear ? linear : cubic;
}

template <typename T>
DirectionalValveParams<T> directional_valve_defaults() {
  return params_from_defaults(kDirectionalValveFields<T>, kDirectionalValveParameters);
}

template <typename T>
T valve_command_saturation(const T& u, double corner_width) {
  return smooth_unit_saturation(u, corner_width);
}

namespace directional_valve_detail {
template <typename T>
T opening(const T& x, const T& leakage, const OpeningTable& table, bool with_leakage) {
  const double lo = table.min_opening();
  const double hi = table.max_opening();
  const T shape = (table(x) - T(lo)) / T(hi - lo);
  if (!with_leakage) return shape;
  return leakage + (T(1.0) - leakage) * shape;
}
}  // namespace directional_valve_detail

template <typename T>
ValveOpenings<T> valve_openings(const T& x, const DirectionalValveParams<T>& p, const DirectionalValveTables& tables,
                                const DirectionalValveEffects& effects) {
  using directional_valve_detail::opening;
  const bool leak = effects.null_leakage;
  return ValveOpenings<T>{opening(x, p.null_leakage_PA, tables.PA, leak), opening(x, p.null_leakage_PB, tables.PB, leak),
                          opening(x, p.null_leakage_AT, tables.AT, leak), opening(x, p.null_leakage_BT, tables.BT, leak)};
}

template <typename T>
T valve_path_flow(const T& nominal_flow, const T& opening, const T& dp, const DirectionalValveSmoothing& smoothing) {
  using std::sqrt;
  return nominal_flow * opening * signed_sqrt(dp, smoothing.laminar_transition_pressure) /
         T(sqrt(kValveNominalPressureDifference));
}

template <typename T>
DirectionalValveFlows<T> directional_valve_flows(const T& x, const T& p_S, const T& p_T, const T& p_A, const T& p_B,
                                                 const DirectionalValveParams<T>& p,
                                                 const DirectionalValveTables& tables,
                                                 const DirectionalValveEffects& effects,
                                                 const DirectionalValveSmoothing& smoothing) {
  return directional_valve_flows(x, p_S, p_T, p_A, p_B, p, PortRestrictions<T>{}, tables, effects, smoothing);
}

template <typename T>
DirectionalValveFlows<T> directional_valve_flows(const T& x, const T& p_S, const T& p_T, const T& p_A, const T& p_B,
                                                 const DirectionalValveParams<T>& p, const PortRestrictions<T>& lines,
                                                 const DirectionalValveTables& tables,
                                                 const DirectionalValveEffects& effects,
                                                 const DirectionalValveSmoothing& smoothing) {
  using std::sqrt;
  const ValveOpenings<T> o = valve_openings(x, p, tables, effects);
  // Path Qn o ssqrt(dp) / sqrt(dpn), or with restrictions: (Qn o / sqrt(dpn)) in series with each.
  auto path = [&](const T& nominal_flow, const T& opening, const std::optional<T>& port,
                  const std::optional<T>& supply, const T& dp) {
    if (!port && !supply) return valve_path_flow(nominal_flow, opening, dp, smoothing);
    T K = nominal_flow * opening / T(sqrt(kValveNominalPressureDifference));
    if (supply) K = series_coefficient(K, *supply);
    if (port) K = series_coefficient(K, *port);
    return T(K * signed_sqrt(dp, smoothing.laminar_transition_pressure));
  };
  const std::optional<T> none;
  DirectionalValveFlows<T> f;
  f.Q_PA = path(p.nominal_flow_PA, o.PA, lines.A, lines.P, T(p_S - p_A));
  f.Q_PB = path(p.nominal_flow_PB, o.PB, lines.B, lines.P, T(p_S - p_B));
  f.Q_AT = path(p.nominal_flow_AT, o.AT, lines.A, none, T(p_A - p_T));
  f.Q_BT = path(p.nominal_flow_BT, o.BT, lines.B, none, T(p_B - p_T));
  f.q_A = f.Q_PA - f.Q_AT;
  f.q_B = f.Q_PB - f.Q_BT;
  f.q_P = f.Q_PA + f.Q_PB;
  f.q_T = f.Q_AT + f.Q_BT;
  return f;
}

}  // namespace hydroid
