#pragma once
// The `valve_bench` system: the report's 4/3 proportional valve alone on a test bench (stand-in
// for the rig that measured the report's valve data 1-5: flow against spool position, spool step
// responses, flow against pressure difference at full opening). The four port pressures are
// imposed (measured) inputs; the bench measures the spool position and the two port flows.
//
//   u --[sat |u|<=1]--[delay D]--[2nd order wn, zeta]-- x --> 4/3 valve --A--> qA   (pA imposed)
//                                                          |          --B--> qB   (pB imposed)
//   pS (imposed) ----------------------------------------- P
//   pT (imposed) ----------------------------------------- T
//
// Components (each header documents its equations and positive directions):
//   valve dynamics   models/valve/valve_dynamics.h, report table kReportValveDynamicsParameters
//                    (D = 0.03 s, wn = 40.5 rad/s, zeta = 0.989); slew limit and spool end stops off,
//                    exactly as in the boom system (models/systems/boom.h): command saturation, delay,
//                    linear 2nd-order lag (report Fig. 2).
//   valve            models/valve/directional_valve.h (opening tables, null leakage, four orifices):
//                    Q_ij = Qn_ij o_ij(x) ssqrt(p_i - p_j) / sqrt(dpn); qA = Q_PA - Q_AT, qB = Q_PB - Q_BT.
//
// States (declaration order):
//   0 x          valve spool position [-]
//   1 valve.v    spool lag state [1/s]
// Inputs: u [-] valve command; pS, pT, pA, pB [Pa] the imposed port pressures.
// Outputs: x [-] spool position; qA, qB [m^3/s] flows out of valve ports A and B (into the bench's
//          A and B lines; positive = out of the valve).
// Parameters: valve.natural_frequency, valve.damping_ratio, valve.delay (report valve dynamics) and
//          valve.nominal_flow_PA..BT, valve.null_leakage_PA..BT (directional_valve.h table), with
//          the same names as in the boom system so one parameter file can carry both.
//
// Effects (names are public interface):
//   transport_delay      x follows u(t - valve.delay) (exact delay on the sampled input); off: u(t).
//   valve_null_leakage   the four null-leakage openings L_ij; off: tight closure.
//
// Initial state: spool at rest at the saturated (delayed) command, x = sat(u(t0 - D)), v = 0:
// an exact equilibrium of the lag.

#include <array>
#include <string>

#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/system.h"
#include "models/valve/directional_valve.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

class ValveBenchSystem {
 public:
  enum StateIndex { kSpool, kSpoolRate, kStates };
  enum InputIndex { kInU, kInPS, kInPT, kInPA, kInPB };
  enum OutputIndex { kOutX, kOutQA, kOutQB, kOutputs };
  /// Parameter indices (declaration order).
  enum ParameterIndex { kWn, kZeta, kDelay, kQnPA, kQnPB, kQnAT, kQnBT, kLPA, kLPB, kLAT, kLBT, kParameters };

  /// Valve command saturation corner [-], same as the boom system: error <= 5e-4 at |u| = 1.
  static constexpr double kCommandCornerWidth = 1e-3;

  static const SystemDeclaration& declaration();

  explicit ValveBenchSystem(const EffectSet& effects, const std::string& mode = "");

  template <typename T>
  void derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* state_dot) const;
  template <typename T>
  void outputs(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out) const;
  template <typename T>
  void initial_state(T t0, const T* params, const InputSource<T>& inputs, T* state) const;

 private:
  template <typename T>
  T delayed_command(T t, const T* params, const InputSource<T>& inputs) const;
  template <typename T>
  DirectionalValveParams<T> valve(const T* params) const;

  EffectSet effects_;
  DirectionalValveEffects valve_effects_;
  ValveDynamicsEffects valve_dynamics_effects_{false, false};  // report valve: no slew limit, no end stops
};

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

inline const SystemDeclaration& ValveBenchSystem::declaration() {
  static const SystemDeclaration d = [] {
    SystemDeclaration d;
    d.name = "valve_bench";
    d.description = "4/3 proportional valve on a test bench: imposed port pressures, measured spool position "
                    "and port flows (report valve data 1-5)";
    d.states = {{"x", "1", 1.0, "valve spool position, normalised"},
                {"valve.v", "1/s", 40.0, "valve lag state (spool velocity)"}};
    d.inputs = {{"u", "1", "valve command, normalised to [-1, 1]"},
                {"pS", "Pa", "supply pressure at port P"},
                {"pT", "Pa", "tank pressure at port T"},
                {"pA", "Pa", "imposed pressure at port A"},
                {"pB", "Pa", "imposed pressure at port B"}};
    d.outputs = {{"x", "1", "valve spool position"},
                 {"qA", "m^3/s", "flow out of valve port A"},
                 {"qB", "m^3/s", "flow out of valve port B"}};
    auto& P = d.parameters;
    P.push_back(renamed(kReportValveDynamicsParameters[0], "valve.natural_frequency"));
    P.push_back(renamed(kReportValveDynamicsParameters[1], "valve.damping_ratio"));
    P.push_back(renamed(kReportValveDynamicsParameters[2], "valve.delay"));
    declare_component(&P, "valve", kDirectionalValveParameters);  // kQnPA.. kLBT
    d.effects = {
        {Effect::transport_delay, {"valve.delay"}, "spool follows u(t - D), report Fig. 2"},
        {Effect::valve_null_leakage,
         {"valve.null_leakage_PA", "valve.null_leakage_PB", "valve.null_leakage_AT", "valve.null_leakage_BT"},
         "null-leakage openings of the four valve paths (report look-up tables)"},
    };
    d.modes = {};
    return d;
  }();
  return d;
}

inline ValveBenchSystem::ValveBenchSystem(const EffectSet& effects, const std::string& mode) : effects_(effects) {
  (void)declaration().mode(mode);  // one mode; throws std::out_of_range for an unknown name
  valve_effects_.null_leakage = effects.has(Effect::valve_null_leakage);
}

template <typename T>
T ValveBenchSystem::delayed_command(T t, const T* p, const InputSource<T>& in) const {
  const T u = effects_.has(Effect::transport_delay) ? in(kInU, T(t - p[kDelay])) : in(kInU, t);
  return valve_command_saturation(u, kCommandCornerWidth);
}

template <typename T>
DirectionalValveParams<T> ValveBenchSystem::valve(const T* p) const {
  // The valve's eight fields sit in table order from kQnPA (declare_component above).
  return params_from_block(kDirectionalValveFields<T>, p + kQnPA);
}

template <typename T>
void ValveBenchSystem::derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* ds) const {
  ValveDynamicsParams<T> vd;
  vd.natural_frequency = p[kWn];
  vd.damping_ratio = p[kZeta];
  vd.delay = p[kDelay];
  vd.slew_rate_limit = T(1.0);  // not read: slew limit off
  const ValveDynamicsDerivative<T> r =
      valve_dynamics_derivative(delayed_command(t, p, in), s[kSpool], s[kSpoolRate], vd, valve_dynamics_effects_);
  ds[kSpool] = r.x_dot;
  ds[kSpoolRate] = r.v_dot;
}

template <typename T>
void ValveBenchSystem::outputs(T t, const T* s, const T* p, const InputSource<T>& in, T* out) const {
  const DirectionalValveFlows<T> f = directional_valve_flows(s[kSpool], in(kInPS, t), in(kInPT, t), in(kInPA, t),
                                                             in(kInPB, t), valve(p), report_opening_tables(),
                                                             valve_effects_);
  out[kOutX] = s[kSpool];
  out[kOutQA] = f.q_A;
  out[kOutQB] = f.q_B;
}

template <typename T>
void ValveBenchSystem::initial_state(T t0, const T* p, const InputSource<T>& in, T* s) const {
  s[kSpool] = delayed_command(t0, p, in);
  s[kSpoolRate] = T(0.0);
}

}  // namespace hydroid
