#pragma once
// The `actuator` system: one servohydraulic actuator of the six-axis shaking table (paper Fig. 9,
// Fig. 14) with its share of the table mass: three-stage servovalve dynamics with slew-rate limit and
// spool end stops, spool overlap, four turbulent orifices with optional null leakage, manifold and
// valve-body pressure losses, symmetric cylinder with cross-piston leakage and cross-port bleed,
// accumulator supply with pump flow limit, cylinder mount and pushrod compliance, a small piston
// friction. Open loop: the valve command u is the input.
//
//   u --[delay D]--[Fig. 7: 2nd-order lag, slew Sr, |x| <= 1]-- x --[overlap]-- xv
//                                                                              |
//   accumulator (va, pa) --q_s--> servovalve orifices --pv1/pv2--[Kb, Kf]-- p1, p2 cylinder
//                                                                              | fh - friction
//   ground --[Km, Cm]-- body Mc (ym) ==== piston Mp (ya) --[Kp, Cp]-- table share Mt (yt)
//
// Components (each header documents its equations, positive directions and regularisation):
//   valve dynamics   models/valve/valve_dynamics.h          paper eqs. (16)-(17), Fig. 7
//   servovalve       models/valve/servovalve.h              eqs. (7)-(15)
//   cylinder         models/cylinder/symmetric_cylinder.h   eqs. (1)-(6)
//   supply           models/accumulator/accumulator.h       eqs. (20)-(24)
//   mechanics        models/mechanics/actuator_compliance.h eqs. (25)-(29), (A1)
//
// States (declaration order):
//   0 x              spool position [-]              6 piston.ya       piston displacement [m]
//   1 valve.v        spool lag state [1/s]           7 piston.ya_dot   piston velocity [m/s]
//   2 pA             chamber 1 pressure state [Pa]   8 table.yt        table displacement at the joint [m]
//   3 pB             chamber 2 pressure state [Pa]   9 table.yt_dot    table velocity [m/s]
//   4 mount.ym       cylinder body displacement [m]  10 accumulator.va  gas volume [m^3]
//   5 mount.ym_dot   cylinder body velocity [m/s]
// Input: u [-] valve command (normalised).
// Outputs: y = yc = ya - ym (LVDT, eq. 29), v = yc_dot, a = ya'' (piston accelerometer, absolute),
//   pA, pB (physical chamber pressures, p1 and p2 of the paper), F (load cell: pushrod force ft,
//   compression > 0), x (spool), qA = q1 (into side 1), qB = q2 (OUT of side 2, the paper's sign),
//   pS = pa (supply pressure at the valve).
//
// Effects (names are public interface):
//   transport_delay       u(t - valve.delay), exact (open loop, the input is a table). Off: D = 0.
//   slew_rate_limit       Fig. 7 block (a), |x'| <= valve.slew_rate_limit. The end stops |x| <= 1
//                         (block (b)) are always modelled.
//   valve_overlap         eqs. (7)-(9) with valve.overlap. Off: xv = x.
//   valve_null_leakage    valve.null_opening on every land. Off: tight lands.
//   pressure_losses       eqs. (14)-(15), Kb = valve.body_coefficient, Kf = manifold.flow_coefficient,
//                         solved in series with the orifices. Off: pv = p.
//   internal_leakage      cylinder.leakage_coefficient (laminar, eq. 1-2).
//   cross_port_bleed      cylinder.bleed_coefficient (turbulent, eq. 1-2).
//   coulomb_friction      friction.coulomb_force smooth_sign(yc_dot, 1 mm/s) on the piston (hydrostatic
//                         bearings: small; the ball joints' friction is lumped here, paper Sec. 3.3).
//   viscous_friction      friction.viscous_coefficient yc_dot on the piston.
//   mount_compliance      eqs. (25)-(26): mount Km, Cm, Mc and pushrod Kp, Cp. Off: rigid mount (ym = 0)
//                         and rigid pushrod (piston and table share one motion, yt = ya).
//   supply_pressure_drop  eqs. (20)-(24): the valve sees pa(va) of the accumulator, which discharges
//                         when q_s exceeds pump.flow. Off: pa = supply.pressure, va frozen.
//   The defaults of accumulator.volume and pump.flow are this actuator's 1/7 share of the table's
//   (assumed) 100 l accumulator and 600 l/min pump.
// Always on: spool end stops, chamber minimum volume and cavitation floor (component headers).
//
// Consistent initial state: the valve spool at its steady state for u(t0) (x = clamp(u, -1, 1)), the
// accumulator full (va = Vs, pa = Ps), ym = ya = yt = 0, and the pressures and velocity of steady
// motion: constant velocity w with q1 = q2 = A w + q_l(p1 - p2) and fh = friction(w) (the table
// share is a free mass, so the pushrod carries no force). For u(t0) inside the overlap (and always
// for u = 0) this is the static equilibrium w = 0, p1 = p2 = (Ps + Pr)/2. Solved by Newton on doubles,
// then one Newton correction in T so the initial state carries its parameter derivatives.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "models/accumulator/accumulator.h"
#include "models/cylinder/symmetric_cylinder.h"
#include "models/mechanics/actuator_compliance.h"
#include "models/numerics/smooth.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/system.h"
#include "models/valve/servovalve.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid {

class ActuatorSystem {
 public:
  enum StateIndex { kX, kLag, kP1, kP2, kYm, kYmDot, kYa, kYaDot, kYt, kYtDot, kVa, kStates };
  enum InputIndex { kInU };
  enum OutputIndex { kOutY, kOutV, kOutA, kOutPA, kOutPB, kOutF, kOutX, kOutQA, kOutQB, kOutPS, kOutputs };
  /// Flat parameter order (checked against the declaration's names by the tests).
  enum ParameterIndex {
    kWn, kZeta, kDelay, kSlew,                                   // valve dynamics
    kKv, kOverlap, kNullOpening, kKb, kKf, kPr,                  // servovalve
    kArea, kHalfVolume, kBulk, kCl, kCb, kMinVolume, kPvap,      // cylinder
    kKm, kCm, kMc, kMp, kKp, kCp, kMt,                           // mechanics
    kPs, kV0, kP0, kN, kQp,                                      // supply
    kFc, kBv,                                                    // friction
    kParameters
  };

  static constexpr double kFrictionVelocityWidth = 1e-3;  ///< [m/s] smooth_sign width of the Coulomb friction
  static constexpr int kNewtonIterations = 30;            ///< initial-state solve (converges in < 10)

  static const SystemDeclaration& declaration();

  explicit ActuatorSystem(const EffectSet& effects);

  const EffectSet& effects() const { return effects_; }

  template <typename T>
  void derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* state_dot) const;
  template <typename T>
  void outputs(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out) const;
  template <typename T>
  void initial_state(T t0, const T* params, const InputSource<T>& inputs, T* state) const;
  /// Both from one evaluation (models/system/system.h: the optional member simulate_rk4 uses).
  template <typename T>
  void outputs_and_derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out,
                               T* state_dot) const;

  /// Everything derived from one state (shared by derivatives, outputs and the equilibrium solve).
  template <typename T>
  struct Evaluation {
    T u;               ///< delayed command
    T p1, p2;          ///< physical pressures
    T pa;              ///< supply pressure
    ServovalveFlows<T> flows;
    T y_c, y_c_dot;    ///< LVDT position and velocity
    T friction;        ///< piston friction force, opposing y_c_dot
    T f_net;           ///< fh - friction, between body and piston
    T pushrod_force;   ///< load cell
    std::array<T, kStates> state_dot;
  };
  template <typename T>
  Evaluation<T> evaluate(T t, const T* state, const T* params, const InputSource<T>& inputs) const;
  template <typename T>
  void write_outputs(const Evaluation<T>& e, const T* state, T* out) const;

  // Building blocks shared with the seven-actuator `table` system (models/systems/table.h).

  /// The component parameter structs from the flat parameter array (effects applied: friction terms
  /// of switched-off effects are 0).
  template <typename T>
  struct Components {
    ValveDynamicsParams<T> valve_dynamics;
    ServovalveParams<T> valve;
    SymmetricCylinderParams<T> cylinder;
    ActuatorComplianceParams<T> mechanics;
    AccumulatorParams<T> supply;
    T coulomb_force, viscous_coefficient;
  };
  template <typename T>
  Components<T> components(const T* p) const;

  /// Steady motion of one actuator at spool position x (steady, = clamp(u, -1, 1)) carrying the
  /// constant load force `load` [N] (pushrod compression) with supply pa = Ps: pressures p1, p2
  /// (states) and velocity w solving q1 = q2 = A w + q_l, fh - friction(w) = load. Newton on doubles,
  /// then one Newton step in T (the result carries its parameter derivatives).
  template <typename T>
  std::array<T, 3> steady_motion(const T* params, const T& x, const T& load) const;

  const ValveDynamicsEffects& valve_dynamics_effects() const { return valve_dynamics_effects_; }
  const ServovalveEffects& valve_effects() const { return valve_effects_; }
  const SymmetricCylinderEffects& cylinder_effects() const { return cylinder_effects_; }
  const ActuatorComplianceEffects& mechanics_effects() const { return mechanics_effects_; }

 private:
  /// Steady-motion residual r(z), z = [p1, p2, w] (scaled), for the initial state.
  template <typename T>
  void steady_residual(const Components<T>& c, const T& x, const T& load, const T* z, T* r) const;

  EffectSet effects_;
  ValveDynamicsEffects valve_dynamics_effects_;
  ServovalveEffects valve_effects_;
  SymmetricCylinderEffects cylinder_effects_;
  ActuatorComplianceEffects mechanics_effects_;
};

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

inline const SystemDeclaration& ActuatorSystem::declaration() {
  static const SystemDeclaration d = [] {
    SystemDeclaration d;
    d.name = "actuator";
    d.description = "one shaking-table actuator (Plummer 2008): servovalve with slew limit and overlap, "
                    "pressure losses, symmetric cylinder with leakage and bleed, accumulator, mount and "
                    "pushrod compliance, table mass share";
    d.states = {
        {"x", "1", 1.0, "valve spool position, normalised"},
        {"valve.v", "1/s", 100.0, "valve lag state (spool velocity when unconstrained)"},
        {"pA", "Pa", 1e7, "chamber 1 pressure state (below the cavitation pressure: cavity volume)"},
        {"pB", "Pa", 1e7, "chamber 2 pressure state"},
        {"mount.ym", "m", 1e-4, "cylinder body displacement (mount deflection)"},
        {"mount.ym_dot", "m/s", 1e-2, "cylinder body velocity"},
        {"piston.ya", "m", 0.05, "piston displacement from the mount"},
        {"piston.ya_dot", "m/s", 0.5, "piston velocity"},
        {"table.yt", "m", 0.05, "table displacement at the actuator joint"},
        {"table.yt_dot", "m/s", 0.5, "table velocity at the actuator joint"},
        {"accumulator.va", "m^3", 0.01, "accumulator gas volume (supply_pressure_drop)"},
    };
    d.inputs = {{"u", "1", "valve command, normalised to [-1, 1]"}};
    d.outputs = {{"y", "m", "LVDT: piston position relative to the cylinder body (eq. 29)"},
                 {"v", "m/s", "piston velocity relative to the cylinder body"},
                 {"a", "m/s^2", "piston acceleration (absolute)"},
                 {"pA", "Pa", "chamber 1 pressure (p1)"},
                 {"pB", "Pa", "chamber 2 pressure (p2)"},
                 {"F", "N", "load cell: pushrod force, compression > 0"},
                 {"x", "1", "valve spool position"},
                 {"qA", "m^3/s", "valve flow into chamber 1 (q1)"},
                 {"qB", "m^3/s", "valve flow out of chamber 2 (q2, the paper's sign)"},
                 {"pS", "Pa", "supply pressure at the valve (pa)"}};
    auto& P = d.parameters;
    declare_component(&P, "valve", kValveDynamicsParameters);  // kWn .. kSlew
    P.push_back(renamed(kServovalveParameters[0], "valve.flow_coefficient"));
    P.push_back(renamed(kServovalveParameters[1], "valve.overlap"));
    P.push_back(renamed(kServovalveParameters[2], "valve.null_opening"));
    P.push_back(renamed(kServovalveParameters[3], "valve.body_coefficient"));
    P.push_back(renamed(kServovalveParameters[4], "manifold.flow_coefficient"));
    P.push_back(renamed(kServovalveParameters[5], "supply.return_pressure"));
    declare_component(&P, "cylinder", kSymmetricCylinderParameters);  // kArea .. kPvap
    P.push_back(renamed(kActuatorComplianceParameters[0], "mount.stiffness"));
    P.push_back(renamed(kActuatorComplianceParameters[1], "mount.damping"));
    P.push_back(renamed(kActuatorComplianceParameters[2], "mount.body_mass"));
    P.push_back(renamed(kActuatorComplianceParameters[3], "piston.mass"));
    P.push_back(renamed(kActuatorComplianceParameters[4], "pushrod.stiffness"));
    P.push_back(renamed(kActuatorComplianceParameters[5], "pushrod.damping"));
    P.push_back(renamed(kActuatorComplianceParameters[6], "table.mass_share"));
    P.push_back(renamed(kAccumulatorParameters[0], "supply.pressure"));
    ParameterInfo volume = renamed(kAccumulatorParameters[1], "accumulator.volume");
    volume.default_value = volume.scale = 0.1 / 7.0;
    volume.source = "paper eq. (21); value assumed (1/7 share of a 100 l accumulator)";
    P.push_back(volume);
    P.push_back(renamed(kAccumulatorParameters[2], "accumulator.precharge_pressure"));
    P.push_back(renamed(kAccumulatorParameters[3], "accumulator.polytropic_index"));
    ParameterInfo pump = renamed(kAccumulatorParameters[4], "pump.flow");
    pump.default_value = pump.scale = 0.01 / 7.0;
    pump.source = "paper eqs. (23)-(24); value assumed (1/7 share of 600 l/min)";
    P.push_back(pump);
    P.push_back({"friction.coulomb_force", "Fc", "N", 500.0, 0.0, 2e4, 500.0,
                 "assumed (hydrostatic bearings: very low; ball-joint friction lumped, paper Sec. 3.3)",
                 "Coulomb friction on the piston"});
    P.push_back({"friction.viscous_coefficient", "b", "N s/m", 2000.0, 0.0, 1e6, 2000.0, "assumed",
                 "viscous friction on the piston"});
    d.effects = {
        {Effect::transport_delay, {"valve.delay"}, "u(t - D), paper eq. (17)"},
        {Effect::slew_rate_limit, {"valve.slew_rate_limit"}, "spool velocity limit, paper Fig. 7 (a)"},
        {Effect::valve_overlap, {"valve.overlap"}, "effective opening xv(x), paper eqs. (7)-(9)"},
        {Effect::valve_null_leakage, {"valve.null_opening"}, "constant opening of every land"},
        {Effect::pressure_losses, {"valve.body_coefficient", "manifold.flow_coefficient"},
         "manifold and valve-body losses in series with the orifices, paper eqs. (14)-(15)"},
        {Effect::internal_leakage, {"cylinder.leakage_coefficient"}, "laminar cross-piston leakage, eqs. (1)-(2)"},
        {Effect::cross_port_bleed, {"cylinder.bleed_coefficient"}, "turbulent cross-port bleed, eqs. (1)-(2)"},
        {Effect::coulomb_friction, {"friction.coulomb_force"}, "Fc smooth_sign(v) on the piston"},
        {Effect::viscous_friction, {"friction.viscous_coefficient"}, "b v on the piston"},
        {Effect::mount_compliance,
         {"mount.stiffness", "mount.damping", "mount.body_mass", "pushrod.stiffness", "pushrod.damping"},
         "mount and pushrod compliance, paper eqs. (25)-(28)",
         {"mount.stiffness", "mount.body_mass", "pushrod.stiffness"}},
        {Effect::supply_pressure_drop,
         {"accumulator.volume", "accumulator.precharge_pressure", "accumulator.polytropic_index", "pump.flow"},
         "accumulator discharge when the valve draws more than the pump flow, eqs. (20)-(24)"},
    };
    return d;
  }();
  return d;
}

inline ActuatorSystem::ActuatorSystem(const EffectSet& effects) : effects_(effects) {
  valve_dynamics_effects_.slew_rate_limit = effects.has(Effect::slew_rate_limit);
  valve_dynamics_effects_.spool_saturation = true;
  valve_effects_.overlap = effects.has(Effect::valve_overlap);
  valve_effects_.null_leakage = effects.has(Effect::valve_null_leakage);
  valve_effects_.pressure_losses = effects.has(Effect::pressure_losses);
  cylinder_effects_.internal_leakage = effects.has(Effect::internal_leakage);
  cylinder_effects_.cross_port_bleed = effects.has(Effect::cross_port_bleed);
  cylinder_effects_.cavitation = true;
  mechanics_effects_.mount_compliance = effects.has(Effect::mount_compliance);
  mechanics_effects_.pushrod_compliance = effects.has(Effect::mount_compliance);
}

template <typename T>
ActuatorSystem::Components<T> ActuatorSystem::components(const T* p) const {
  Components<T> c;
  c.valve_dynamics = params_from_block(kValveDynamicsFields<T>, p + kWn);
  c.valve = {p[kKv], p[kOverlap], p[kNullOpening], p[kKb], p[kKf], p[kPr]};
  c.cylinder = params_from_block(kSymmetricCylinderFields<T>, p + kArea);
  c.mechanics = {p[kKm], p[kCm], p[kMc], p[kMp], p[kKp], p[kCp], p[kMt]};
  c.supply = {p[kPs], p[kV0], p[kP0], p[kN], p[kQp]};
  c.coulomb_force = effects_.has(Effect::coulomb_friction) ? p[kFc] : T(0.0);
  c.viscous_coefficient = effects_.has(Effect::viscous_friction) ? p[kBv] : T(0.0);
  return c;
}

template <typename T>
ActuatorSystem::Evaluation<T> ActuatorSystem::evaluate(T t, const T* s, const T* p, const InputSource<T>& in) const {
  const Components<T> c = components(p);
  Evaluation<T> e;
  e.u = in(kInU, effects_.has(Effect::transport_delay) ? T(t - c.valve_dynamics.delay) : t);
  const ValveDynamicsDerivative<T> vd =
      valve_dynamics_derivative(e.u, s[kX], s[kLag], c.valve_dynamics, valve_dynamics_effects_);
  const bool accumulator = effects_.has(Effect::supply_pressure_drop);
  e.pa = accumulator ? accumulator_pressure(s[kVa], c.supply) : c.supply.supply_pressure;
  e.p1 = physical_pressure(s[kP1], c.cylinder, cylinder_effects_);
  e.p2 = physical_pressure(s[kP2], c.cylinder, cylinder_effects_);
  e.flows = servovalve_flows(s[kX], e.pa, e.p1, e.p2, c.valve, valve_effects_);

  ActuatorMechanicsState<T> m{s[kYm], s[kYmDot], s[kYa], s[kYaDot], s[kYt], s[kYtDot]};
  const std::array<T, 2> rel = relative_piston_motion(m);
  e.y_c = rel[0];
  e.y_c_dot = rel[1];
  const std::array<T, 2> pdot = cylinder_pressure_derivatives(e.flows.q1, e.flows.q2, e.y_c, e.y_c_dot, s[kP1], s[kP2],
                                                               c.cylinder, cylinder_effects_);
  e.friction = c.coulomb_force * smooth_sign(e.y_c_dot, kFrictionVelocityWidth) + c.viscous_coefficient * e.y_c_dot;
  e.f_net = hydraulic_force(s[kP1], s[kP2], c.cylinder, cylinder_effects_) - e.friction;  // eq. (6) - friction
  const ActuatorMechanicsState<T> md = actuator_mechanics_derivative(m, e.f_net, c.mechanics, mechanics_effects_);
  e.pushrod_force = mechanics_effects_.pushrod_compliance ? pushrod_force(m, c.mechanics)
                                                          : T(c.mechanics.table_mass_share * md[kYtDot - kYm]);

  e.state_dot[kX] = vd.x_dot;
  e.state_dot[kLag] = vd.v_dot;
  e.state_dot[kP1] = pdot[0];
  e.state_dot[kP2] = pdot[1];
  for (std::size_t i = 0; i < kActuatorMechanicsSize; ++i) e.state_dot[kYm + i] = md[i];
  e.state_dot[kVa] = accumulator ? accumulator_volume_derivative(s[kVa], e.flows.q_supply, c.supply) : T(0.0);
  return e;
}

template <typename T>
void ActuatorSystem::derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* ds) const {
  const Evaluation<T> e = evaluate(t, s, p, in);
  for (int i = 0; i < kStates; ++i) ds[i] = e.state_dot[i];
}

template <typename T>
void ActuatorSystem::outputs_and_derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* y,
                                             T* ds) const {
  const Evaluation<T> e = evaluate(t, s, p, in);
  write_outputs(e, s, y);
  for (int i = 0; i < kStates; ++i) ds[i] = e.state_dot[i];
}

template <typename T>
void ActuatorSystem::outputs(T t, const T* s, const T* p, const InputSource<T>& in, T* y) const {
  write_outputs(evaluate(t, s, p, in), s, y);
}

template <typename T>
void ActuatorSystem::write_outputs(const Evaluation<T>& e, const T* s, T* y) const {
  y[kOutY] = e.y_c;
  y[kOutV] = e.y_c_dot;
  y[kOutA] = e.state_dot[kYaDot];
  y[kOutPA] = e.p1;
  y[kOutPB] = e.p2;
  y[kOutF] = e.pushrod_force;
  y[kOutX] = s[kX];
  y[kOutQA] = e.flows.q1;
  y[kOutQB] = e.flows.q2;
  y[kOutPS] = e.pa;
}

template <typename T>
void ActuatorSystem::steady_residual(const Components<T>& c, const T& x, const T& load, const T* z, T* r) const {
  // z = [p1 / 1e7, p2 / 1e7, w / 0.1]; residuals scaled by the flow A * 0.1 m/s and the force 1e7 Pa * A.
  const T p1 = T(1e7) * z[0], p2 = T(1e7) * z[1], w = T(0.1) * z[2];
  const T pa = c.supply.supply_pressure;
  const T pp1 = physical_pressure(p1, c.cylinder, cylinder_effects_);
  const T pp2 = physical_pressure(p2, c.cylinder, cylinder_effects_);
  const ServovalveFlows<T> f = servovalve_flows(x, pa, pp1, pp2, c.valve, valve_effects_);
  const T q_l = internal_flow(pp1, pp2, c.cylinder, cylinder_effects_);
  const T q_ref = c.cylinder.piston_area * T(0.1);
  const T friction = c.coulomb_force * smooth_sign(w, kFrictionVelocityWidth) + c.viscous_coefficient * w;
  r[0] = (f.q1 - c.cylinder.piston_area * w - q_l) / q_ref;
  r[1] = (f.q2 - c.cylinder.piston_area * w - q_l) / q_ref;
  r[2] = (hydraulic_force(p1, p2, c.cylinder, cylinder_effects_) - friction - load) /
         (T(1e7) * c.cylinder.piston_area);
}

template <typename T>
std::array<T, 3> ActuatorSystem::steady_motion(const T* p, const T& x0, const T& load) const {
  const Components<T> c = components(p);
  std::vector<double> pd(kParameters);
  for (int i = 0; i < kParameters; ++i) pd[i] = scalar_value(p[i]);
  const Components<double> cd = components(pd.data());
  const double xd = scalar_value(x0), load_d = scalar_value(load);
  const double p_mid = 0.5 * (pd[kPs] + pd[kPr]);
  const double dp_load = load_d / pd[kArea];
  Eigen::Vector3d z((p_mid + 0.5 * dp_load) / 1e7, (p_mid - 0.5 * dp_load) / 1e7, 0.0);
  // Start velocity from the valve flow at the load pressures, so Newton begins near the solution.
  {
    const ServovalveFlows<double> f0 =
        servovalve_flows(xd, pd[kPs], 1e7 * z(0), 1e7 * z(1), cd.valve, valve_effects_);
    z(2) = 0.5 * (f0.q1 + f0.q2) / pd[kArea] / 0.1;
  }
  // Jacobian by central differences in the scaled z (step 1e-7: relative error ~1e-8, enough for
  // Newton and for the implicit-function correction below).
  auto residual = [&](const Eigen::Vector3d& zz) {
    double r[3];
    steady_residual(cd, xd, load_d, zz.data(), r);
    return Eigen::Vector3d(r[0], r[1], r[2]);
  };
  auto jacobian = [&](const Eigen::Vector3d& zz) {
    Eigen::Matrix3d Jm;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d a = zz, b = zz;
      a(j) += 1e-7;
      b(j) -= 1e-7;
      Jm.col(j) = (residual(a) - residual(b)) / 2e-7;
    }
    return Jm;
  };
  Eigen::Matrix3d J = jacobian(z);
  for (int it = 0; it < kNewtonIterations; ++it) {
    const Eigen::Vector3d r = residual(z);
    J = jacobian(z);
    if (r.norm() < 1e-13) break;
    Eigen::Vector3d dz = J.fullPivLu().solve(-r);
    // Damping: pressures move by at most 50 bar per iteration.
    const double limit = 5e6 / 1e7;
    const double biggest = std::max(std::abs(dz(0)), std::abs(dz(1)));
    if (biggest > limit) dz *= limit / biggest;
    z += dz;
  }
  // One Newton correction in T: z_T = z - J^-1 r_T(z) carries d z / d params (implicit functions).
  const T zt0[3] = {T(z(0)), T(z(1)), T(z(2))};
  T rt[3];
  steady_residual(c, x0, load, zt0, rt);
  const Eigen::Matrix3d Jinv = J.inverse();
  T zt[3];
  for (int i = 0; i < 3; ++i) zt[i] = zt0[i] - (T(Jinv(i, 0)) * rt[0] + T(Jinv(i, 1)) * rt[1] + T(Jinv(i, 2)) * rt[2]);
  return {T(1e7) * zt[0], T(1e7) * zt[1], T(0.1) * zt[2]};
}

template <typename T>
void ActuatorSystem::initial_state(T t0, const T* p, const InputSource<T>& in, T* s) const {
  const Components<T> c = components(p);
  // Spool steady state for u(t0) (the input is held before the grid, so u(t0 - D) = u(t0)).
  const T u0 = in(kInU, t0);
  T x0 = u0;
  if (u0 > T(1.0)) x0 = T(1.0);
  if (u0 < T(-1.0)) x0 = T(-1.0);
  // Beyond the stop the lag settles at v = wnv (u - x) / (2 zeta) with the gate holding x at the stop.
  const T v0 = c.valve_dynamics.natural_frequency * (u0 - x0) / (T(2.0) * c.valve_dynamics.damping_ratio);
  const std::array<T, 3> z = steady_motion(p, x0, T(0.0));
  s[kX] = x0;
  s[kLag] = v0;
  s[kP1] = z[0];
  s[kP2] = z[1];
  s[kYm] = T(0.0);
  s[kYmDot] = T(0.0);
  s[kYa] = T(0.0);
  s[kYaDot] = z[2];
  s[kYt] = T(0.0);
  s[kYtDot] = z[2];
  s[kVa] = full_gas_volume(c.supply);
}

static_assert(check_system<ActuatorSystem>());

}  // namespace hydroid
