#pragma once
// Toy system for the system-fit tests: a proportional valve driving a symmetric cylinder with two
// oil columns and a mass, supply pressure pS measured (an input the model does not compute).
//
//   u --[1st-order lag tau_v]--> x --> 4-land valve (K_v, laminar below 1 bar) --qA--> chamber A
//   pS (input) ---------------------------------------------------qB <--- chamber B    | A (pA - pB)
//   pT (parameter, tank)                                                    mass m, viscous b,
//                                                                           Coulomb Fc, leakage Cl
// Equations (positive x: P -> A and B -> T; positive y, v: extending, chamber A grows):
//   dx/dt  = (u - x) / tau_v
//   qA     = K_v [x+ ssqrt(pS - pA) - x- ssqrt(pA - pT)],   qB = K_v [x+ ssqrt(pB - pT) - x- ssqrt(pS - pB)]
//            (qB out of chamber B; x+ = smooth_positive(x, 1e-3), x- = smooth_positive(-x, 1e-3);
//             ssqrt = signed_sqrt with a 1 bar laminar transition)
//   dpA/dt = B / (V0 + A y) (qA - A v - Cl (pA - pB))
//   dpB/dt = B / (V0 - A y) (A v + Cl (pA - pB) - qB)
//   m dv/dt = A (pA - pB) - b v - Fc smooth_sign(v, 1 mm/s),   dy/dt = v
// Nominal: hydraulic natural frequency sqrt(2 B A^2 / (V0 m)) = 490 rad/s, damping ratio ~0.05.
// Modes: open_loop (inputs u, pS) and closed_loop (inputs theta_ref, pS): a P position controller
//   u = smooth_clamp(K_p (theta_ref - y), -1, 1) is part of the system; the toy reuses the data
//   contract's reference name theta_ref for its position reference [m].
// Initial state: x = u(t0), y = v = 0, pA = pB = (pS + pT)/2 -- an equilibrium for u(t0) = 0
// (the tests start their commands and references at 0).

#include <string>
#include <vector>

#include "ident/simulation/simulation_templates.h"
#include "ident/system_fit/fit_templates.h"
#include "models/numerics/smooth.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/system.h"

namespace hydroid::testing {

class ToyCylinder {
 public:
  enum State { kX, kPA, kPB, kY, kV };
  enum Input { kU, kRef, kPS };
  enum Param { kTau, kKv, kBulk, kMass, kViscous, kCoulomb, kLeakage, kArea, kHalfVolume, kTank, kGain };

  static const SystemDeclaration& declaration() {
    static const SystemDeclaration d = [] {
      SystemDeclaration d;
      d.name = "toy_cylinder";
      d.description = "valve, symmetric cylinder with two oil columns, mass (system-fit test toy)";
      d.states = {{"x", "1", 1.0, "spool position"},
                  {"pA", "Pa", 1e7, "chamber A pressure"},
                  {"pB", "Pa", 1e7, "chamber B pressure"},
                  {"y", "m", 1e-2, "piston position"},
                  {"v", "m/s", 1e-1, "piston velocity"}};
      d.inputs = {{"u", "1", "valve command (open loop)"},
                  {"theta_ref", "m", "position reference (closed loop)"},
                  {"pS", "Pa", "supply pressure"}};
      d.outputs = {{"y", "m", "piston position"},
                   {"v", "m/s", "piston velocity"},
                   {"pA", "Pa", "chamber A pressure"},
                   {"pB", "Pa", "chamber B pressure"},
                   {"x", "1", "spool position"}};
      d.parameters = {
          {"valve.time_constant", "tau_v", "s", 5e-3, 2e-4, 0.05, 1e-3, "assumed", "spool lag"},
          {"valve.flow_coefficient", "K_v", "m^3/(s Pa^0.5)", 9e-8, 1e-9, 1e-6, 1e-7, "assumed", "orifice coefficient"},
          {"oil.bulk_modulus", "B", "Pa", 1.2e9, 2e8, 3e9, 1e9, "assumed", "effective bulk modulus"},
          {"load.mass", "m", "kg", 50.0, 10.0, 500.0, 10.0, "assumed", "moving mass"},
          {"friction.viscous_coefficient", "b", "N s/m", 2000.0, 0.0, 1e5, 1e3, "assumed", "viscous friction"},
          {"friction.coulomb_force", "F_c", "N", 100.0, 0.0, 5000.0, 100.0, "assumed", "Coulomb friction"},
          {"cylinder.leakage_coefficient", "C_l", "m^3/(s Pa)", 1e-12, 0.0, 1e-10, 1e-12, "assumed", "A -> B leakage"},
          {"cylinder.area", "A", "m^2", 1e-3, 1e-4, 1e-2, 1e-3, "assumed", "piston area"},
          {"cylinder.half_volume", "V_0", "m^3", 2e-4, 1e-5, 1e-2, 1e-4, "assumed", "chamber volume at y = 0"},
          {"tank.pressure", "p_T", "Pa", 0.0, 0.0, 1e6, 1e5, "assumed", "tank pressure"},
          {"controller.gain", "K_p", "1/m", 100.0, 1.0, 1e4, 100.0, "assumed", "P position controller gain"}};
      d.modes = {{"open_loop", {"u", "pS"}, "valve command u given"},
                 {"closed_loop", {"theta_ref", "pS"}, "P position controller, reference theta_ref given"}};
      d.effects = {{Effect::coulomb_friction, {"friction.coulomb_force"}, "Fc smooth_sign(v, 1 mm/s)"},
                   {Effect::internal_leakage, {"cylinder.leakage_coefficient"}, "Cl (pA - pB)"}};
      return d;
    }();
    return d;
  }

  explicit ToyCylinder(const EffectSet& effects, const std::string& mode = "")
      : coulomb_(effects.has(Effect::coulomb_friction)),
        leakage_(effects.has(Effect::internal_leakage)),
        closed_loop_(mode == "closed_loop") {}

  template <typename T>
  T command(T t, const T* s, const T* p, const InputSource<T>& in) const {
    if (!closed_loop_) return in(kU, t);
    return smooth_clamp(T(p[kGain] * (in(kRef, t) - s[kY])), -1.0, 1.0, 1e-3);
  }

  template <typename T>
  void derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* ds) const {
    const T u = command(t, s, p, in), pS = in(kPS, t);
    const T xp = smooth_positive(s[kX], 1e-3), xn = smooth_positive(T(-s[kX]), 1e-3);
    const double dp_t = 1e5;
    const T qA = p[kKv] * (xp * signed_sqrt(T(pS - s[kPA]), dp_t) - xn * signed_sqrt(T(s[kPA] - p[kTank]), dp_t));
    const T qB = p[kKv] * (xp * signed_sqrt(T(s[kPB] - p[kTank]), dp_t) - xn * signed_sqrt(T(pS - s[kPB]), dp_t));
    const T ql = leakage_ ? T(p[kLeakage] * (s[kPA] - s[kPB])) : T(0.0);
    const T a = p[kArea];
    ds[kX] = (u - s[kX]) / p[kTau];
    ds[kPA] = p[kBulk] / (p[kHalfVolume] + a * s[kY]) * (qA - a * s[kV] - ql);
    ds[kPB] = p[kBulk] / (p[kHalfVolume] - a * s[kY]) * (a * s[kV] + ql - qB);
    T force = a * (s[kPA] - s[kPB]) - p[kViscous] * s[kV];
    if (coulomb_) force -= p[kCoulomb] * smooth_sign(s[kV], 1e-3);
    ds[kV] = force / p[kMass];
    ds[kY] = s[kV];
  }
  template <typename T>
  void outputs(T, const T* s, const T*, const InputSource<T>&, T* y) const {
    y[0] = s[kY];
    y[1] = s[kV];
    y[2] = s[kPA];
    y[3] = s[kPB];
    y[4] = s[kX];
  }
  template <typename T>
  void initial_state(T t0, const T* p, const InputSource<T>& in, T* s) const {
    s[kX] = closed_loop_ ? smooth_clamp(T(p[kGain] * in(kRef, t0)), -1.0, 1.0, 1e-3) : in(kU, t0);
    s[kPA] = T(0.5) * (in(kPS, t0) + p[kTank]);
    s[kPB] = s[kPA];
    s[kY] = T(0.0);
    s[kV] = T(0.0);
  }

 private:
  bool coulomb_, leakage_, closed_loop_;
};

/// Effects and truth of the toy fit tests: Coulomb friction and leakage on, the declared defaults
/// with the leakage at 2e-12 (twice its default, so a fit from the defaults has to move it).
inline const EffectSet kToyEffects{Effect::coulomb_friction, Effect::internal_leakage};

inline std::vector<double> toy_truth() {
  std::vector<double> p;
  for (const auto& row : ToyCylinder::declaration().parameters) p.push_back(row.default_value);
  p[ToyCylinder::kLeakage] = 2e-12;
  return p;
}

/// Registers the toy's fit entry (fit_system<ToyCylinder>) once per process; compiled once in
/// hydroid_toy_system_fit (toy_cylinder_fit.cc) for every test that fits the toy, as its eight Jet
/// widths cost ~40 s of compilation in each translation unit that instantiates them.
bool register_toy_cylinder_fit();

}  // namespace hydroid::testing

// Compiled once, in toy_cylinder_fit.cc (a test using ShootingCost<ToyCylinder> or simulate_rk4 on
// the toy links those).
namespace hydroid {
HYDROID_SIMULATION_TEMPLATES(extern template, testing::ToyCylinder)
HYDROID_FIT_TEMPLATES(extern template, testing::ToyCylinder)
}  // namespace hydroid
