#pragma once
// The `boom` system: the excavator-arm circuit of the report (Fig. 1): supply, 4/3 proportional
// valve, hoses A and B, differential arm cylinder with friction, boom/arm mechanism with gravity;
// open loop (valve command u given) or closed loop (P controller on the joint angle, theta_ref given).
//
//   pS --[supply line]--> P                                  theta_ref --(+)--[Kp, sat]-- u (closed loop)
//                         |                                                ^-  |
//   u --[sat]--[delay D]--[2nd order]-- x --> 4/3 valve --A--[hose A]--> chamber A |        |
//                                             |        --B--[hose B]--> chamber B  cylinder --> F --> arm --> theta
//   (each hose: its resistance at the valve end, its oil volume with the chamber; see pressure_losses)
//   pT ---------------------------------------T                                              (gravity -y)
//
// Components (each header documents its equations and positive directions):
//   valve dynamics   models/valve/valve_dynamics.h  (report values: D = 0.03 s, wn = 40.5 rad/s,
//                    zeta = 0.989; slew limit and spool end stops off: the report's valve has a
//                    command saturation, a delay and a linear 2nd-order lag, Fig. 2)
//   valve            models/valve/directional_valve.h (opening tables, null leakage, 4 orifices;
//                    structure option "opening_interpolation": "monotone_cubic" (default) or
//                    "linear", the report Simulink model's lookup tables, models/valve/opening_table.h)
//   hoses            models/hose/hose.h             (volume + orifice per line; parameters only, lumped
//                                                   as described under pressure_losses)
//   cylinder         models/cylinder/differential_cylinder.h (chambers, leakage, end stops)
//   friction         models/friction/friction.h     (Stribeck map on the piston velocity)
//   mechanism        models/mechanics/boom_mechanism.h (cylinder kinematics, r x F, gravity)
//   controller       models/control/p_controller.h
//
// States (declaration order):
//   0 x            valve spool position [-]              4 theta      joint angle [rad]
//   1 valve.v      spool lag state [1/s]                 5 omega      joint rate [rad/s]
//   2 pA           chamber A (and hose A) pressure [Pa]  6 delay.z1   Pade state [-] (closed loop + delay)
//   3 pB           chamber B (and hose B) pressure [Pa]  7 delay.z2   Pade state [1/s]
// Inputs: u [-] (open_loop), theta_ref [rad] (closed_loop), pS [Pa], pT [Pa] (constant or measured).
// Outputs: x, y (piston position from the retracted stop), v (piston velocity), F (hydraulic force
// pA A_A - pB A_B), pA, pB, qA, qB (valve port flows into the hoses), theta, omega, u (the command
// before delay: the input u, or the controller output).
//
// Effects (names are public interface) and how they are modelled:
//   transport_delay       valve command delayed by valve.delay: exactly, u(t - D), in open loop; in
//                         closed loop (the command is a state function) by a 2nd-order Pade
//                         approximant e^{-sD} ~ (1 - sD/2 + (sD)^2/12)/(1 + sD/2 + (sD)^2/12) (states
//                         delay.z1, z2; phase error < 1 deg up to wD = 1.6, i.e. 53 rad/s for 30 ms;
//                         regularised by kPadeMinimumDelay below).
//                         Off: no delay (and the delay states stay at rest).
//   valve_null_leakage    the four null-leakage openings valve.null_leakage_* (directional_valve.h);
//                         off: tight closure.
//   coulomb_friction      friction.coulomb_force · smooth_sign(v).
//   stribeck_friction     (friction.static_force - Fc) exp(-(v/vs)^2) smooth_sign(v); with Coulomb off
//                         this is a pure breakaway bump of height Fs.
//   viscous_friction      friction.viscous_coefficient · v.
//   hose_compliance       the hose walls' compliance: hose_*.bulk_modulus is the effective modulus;
//                         off: the hoses are rigid pipes whose oil has the cylinder's bulk modulus
//                         (the hose volume still holds compressible oil). Either way the hose's oil
//                         and the chamber form one pressure node of capacitance V_A/B + V_h/B_h.
//   pressure_losses       the hose orifices hose_*.flow_coefficient, in series with the valve paths of
//                         their port (models/valve/series_orifice.h: path and hose are one orifice);
//                         off: lossless lines. Lumping: the report's Fig. 11-12 draws each hose as a
//                         volume then an orifice, i.e. a second node between valve and chamber. Here
//                         the line's resistance sits at its valve end and its volume at the chamber
//                         end (the other one-segment lumping of the same line). The node between
//                         would add a mode of time constant V_h sqrt(dp_t) / (B_h K_h) ~ 35-70 us
//                         (2-bar resistance between two volumes), far above any sensor bandwidth, that
//                         bounded the explicit step at 7e-5 s; without it RK4 runs at the sample rate.
//                         The valve-side pressure pA + q_A|q_A| / K_h^2 is not a state.
//   internal_leakage      cylinder.internal_leakage across the piston.
//   supply_pressure_drop  the supply line's resistance supply.flow_coefficient between the measured or
//                         constant pS and the valve's P port, in series with the P paths: the P port
//                         sees pS - q_P|q_P| / K_s^2, which falls with the drawn flow. Off: P = pS. The
//                         line's oil volume is lumped with pS: a 2-litre line at 1 GPa behind a 10-bar
//                         resistance has a time constant of 0.27 ms, not resolved by 1 kHz data, and as
//                         a node of its own it bounded the explicit step.
// Not supported (no meaning for this circuit or not in the report): slew_rate_limit, valve_overlap
// (the opening tables contain the measured overlap), cross_port_bleed, mount_compliance.
//
// Consistent initial state (initial_state): the arm at rest in static equilibrium with gravity,
//   open loop:   theta = arm.initial_angle, u = u(t0): chamber pressures and the piston velocity v that
//                make the flows through valve, hoses and leakage consistent (dp/dt = 0 everywhere) and
//                the torques balance (domega/dt = 0). With a leaky closed valve the arm creeps at that
//                v (mm/s): the regularised friction cannot hold a load at v = 0 exactly.
//   closed loop: v = 0; theta near theta_ref(t0) with the small steady error the P controller needs to
//                hold the load, and the matching pressures.
// Solved by a damped Newton iteration on doubles, followed by one Newton correction in T so that the
// initial state carries its derivative with respect to the parameters (implicit-function theorem).

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "models/control/p_controller.h"
#include "models/cylinder/differential_cylinder.h"
#include "models/friction/friction.h"
#include "models/hose/hose.h"
#include "models/mechanics/boom_mechanism.h"
#include "models/numerics/smooth.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/system.h"
#include "models/valve/directional_valve.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

class BoomSystem {
 public:
  enum StateIndex { kSpool, kSpoolRate, kPA, kPB, kTheta, kOmega, kPade1, kPade2, kStates };
  enum InputIndex { kInU, kInThetaRef, kInPS, kInPT };
  enum OutputIndex { kOutX, kOutY, kOutV, kOutF, kOutPA, kOutPB, kOutQA, kOutQB, kOutTheta, kOutOmega, kOutU, kOutputs };

  /// Numerical constants of the system (not parameters; see the component headers for their effect).
  static constexpr double kCommandCornerWidth = 1e-3;  ///< valve command saturation corner [-]: error <= 5e-4
  /// [s] D_min of the Pade's b = (D^2 + D_min^2)/12: keeps its states finite as D -> 0 and its
  /// poles (|lambda| <= sqrt(12)/D_min = 1.7e3 1/s) within one RK4 step per sample at 1 kHz (at
  /// 1e-4 s a closed-loop delay refit needed 18 steps per sample: its corner D = 0 set the step).
  /// The filter stays an all-pass (b s^2 - a s + 1)/(b s^2 + a s + 1) for any D >= 0, exactly 1 at
  /// D = 0 (so the delayed model nests the undelayed one); D_min adds a phase error of
  /// D D_min^2 w^3 / 12, relative D_min^2 w^2 / 12: 0.13 % at 10 Hz (the valve's band is 6.4 Hz).
  static constexpr double kPadeMinimumDelay = 2e-3;

  static const SystemDeclaration& declaration();

  /// `structure`: {"opening_interpolation": "monotone_cubic" (default) | "linear"} (see the header
  /// comment); an undeclared option or choice is std::out_of_range (ident checks user input first).
  explicit BoomSystem(const EffectSet& effects, const std::string& mode = "", const StructureChoices& structure = {});

  bool closed_loop() const { return closed_loop_; }
  const DirectionalValveTables& opening_tables() const { return *tables_; }
  const EffectSet& effects() const { return effects_; }

  template <typename T>
  void derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* state_dot) const;
  template <typename T>
  void outputs(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out) const;
  template <typename T>
  void initial_state(T t0, const T* params, const InputSource<T>& inputs, T* state) const;

  /// How far `state` is from a static equilibrium: the largest |d state_i/dt| / scale_i (theta
  /// excluded in open loop, where the arm may creep at a constant rate). 0 at an exact equilibrium.
  double equilibrium_residual(const double* state, const double* params, const InputTable& inputs, double t0) const;

 private:
  template <typename T>
  struct Components {
    ValveDynamicsParams<T> valve_dynamics;
    DirectionalValveParams<T> valve;
    HoseParams<T> hose_A, hose_B;
    T supply_coefficient;  ///< K_s, supply line resistance
    DifferentialCylinderParams<T> cylinder;
    FrictionParams<T> friction;
    BoomMechanismParams<T> arm;
    PControllerParams<T> controller;
    T delay;
    T initial_angle;
  };
  template <typename T>
  Components<T> components(const T* p) const;

  /// Flows and forces at a state, shared by derivatives(), outputs() and the equilibrium solve.
  template <typename T>
  struct Evaluation {
    T u_command;      ///< command before delay (input u or controller output)
    T y, v;           ///< piston position and velocity
    T F_h, F_rod;     ///< hydraulic force; net force on the rod (hydraulic + end stop - friction)
    T q_vA, q_vB;     ///< valve port flows into the hoses (= the chamber nodes' inflows)
    T q_P;            ///< valve supply flow
    T q_L;            ///< internal leakage A -> B
    T lever;          ///< dL/dtheta
    T torque_sum;     ///< cylinder + gravity torque
  };
  template <typename T>
  Evaluation<T> evaluate(const Components<T>& c, const T* s, const T& u_command, const T& spool, const T& p_S,
                         const T& p_T) const;

  /// Equilibrium residuals r (3) for unknowns z = (pA, pB, third) where third is v (open
  /// loop) or theta (closed loop); also fills the full state.
  template <typename T>
  void equilibrium(const Components<T>& c, const T* z, const T& command_or_ref, const T& p_S, const T& p_T,
                   T* r, T* state) const;

  EffectSet effects_;
  bool closed_loop_ = false;
  ValveDynamicsEffects valve_dynamics_effects_{false, false};
  DirectionalValveEffects valve_effects_;
  DifferentialCylinderEffects cylinder_effects_;
  const DirectionalValveTables* tables_ = &report_opening_tables();
};

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

namespace boom_detail {

/// Parameter indices in declaration order, resolved once by name.
struct ParameterIndex {
  std::size_t wn, zeta, delay;
  // Components' fields in their kXFields order.
  std::array<std::size_t, 8> valve;
  std::array<std::size_t, 3> hose_A, hose_B;
  std::size_t supply;  // supply.flow_coefficient
  std::array<std::size_t, 9> cylinder;
  std::array<std::size_t, 4> friction;
  std::array<std::size_t, 9> arm;
  std::array<std::size_t, 1> controller;
  std::size_t initial_angle;
};

inline const ParameterIndex& parameter_index();

}  // namespace boom_detail

inline const SystemDeclaration& BoomSystem::declaration() {
  static const SystemDeclaration d = [] {
    SystemDeclaration d;
    d.name = "boom";
    d.description = "excavator arm: supply, 4/3 proportional valve, hoses, differential cylinder with friction, "
                    "arm mechanism with gravity; open or closed loop (report)";
    d.states = {
        {"x", "1", 1.0, "valve spool position, normalised"},
        {"valve.v", "1/s", 40.0, "valve lag state (spool velocity when unconstrained)"},
        {"pA", "Pa", 1e7, "cylinder chamber A pressure (and hose A's oil)"},
        {"pB", "Pa", 1e7, "cylinder chamber B pressure (and hose B's oil)"},
        {"theta", "rad", 1.0, "arm joint angle"},
        {"omega", "rad/s", 1.0, "arm joint rate"},
        {"delay.z1", "1", 1.0, "Pade delay state (closed loop with transport_delay)"},
        {"delay.z2", "1/s", 100.0, "Pade delay state rate"},
    };
    d.inputs = {{"u", "1", "valve command, normalised to [-1, 1] (open loop)"},
                {"theta_ref", "rad", "joint angle reference (closed loop)"},
                {"pS", "Pa", "supply pressure"},
                {"pT", "Pa", "tank pressure"}};
    d.outputs = {{"x", "1", "valve spool position"},
                 {"y", "m", "piston position from the retracted stop"},
                 {"v", "m/s", "piston velocity, positive extending"},
                 {"F", "N", "hydraulic force pA A_A - pB A_B"},
                 {"pA", "Pa", "chamber A pressure"},
                 {"pB", "Pa", "chamber B pressure"},
                 {"qA", "m^3/s", "valve port A flow into hose A"},
                 {"qB", "m^3/s", "valve port B flow into hose B"},
                 {"theta", "rad", "arm joint angle"},
                 {"omega", "rad/s", "arm joint rate"},
                 {"u", "1", "valve command before delay (input or controller output)"}};
    auto& P = d.parameters;
    P.push_back(renamed(kReportValveDynamicsParameters[0], "valve.natural_frequency"));
    P.push_back(renamed(kReportValveDynamicsParameters[1], "valve.damping_ratio"));
    P.push_back(renamed(kReportValveDynamicsParameters[2], "valve.delay"));
    declare_component(&P, "valve", kDirectionalValveParameters);
    declare_component(&P, "hose_A", kHoseParameters);
    declare_component(&P, "hose_B", kHoseParameters);
    declare_component(&P, "cylinder", kDifferentialCylinderParameters);
    declare_component(&P, "friction", kFrictionParameters);
    declare_component(&P, "arm", kBoomMechanismParameters);
    declare_component(&P, "controller", kPControllerParameters);
    P.push_back({"arm.initial_angle", "theta_0", "rad", -50.0 * M_PI / 180.0, -M_PI, M_PI, 1.0,
                 "report step references (-50 deg)", "joint angle at t0 in open loop (closed loop: near theta_ref)"});
    P.push_back({"supply.flow_coefficient", "K_s", "m^3/(s Pa^0.5)", 1.667e-6, 1e-9, 1e-3, 1.667e-6,
                 "assumed (10 bar at 100 L/min)", "supply line resistance, q = K_s sqrt(pS - p_P)"});
    d.effects = {
        {Effect::transport_delay, {"valve.delay"}, "u(t - D) open loop; 2nd-order Pade in closed loop"},
        {Effect::valve_null_leakage,
         {"valve.null_leakage_PA", "valve.null_leakage_PB", "valve.null_leakage_AT", "valve.null_leakage_BT"},
         "null-leakage openings of the four valve paths (report look-up tables)"},
        {Effect::coulomb_friction, {"friction.coulomb_force"}, "Fc smooth_sign(v)"},
        {Effect::stribeck_friction, {"friction.static_force", "friction.stribeck_velocity"},
         "(Fs - Fc) exp(-(v/vs)^2) smooth_sign(v)"},
        {Effect::viscous_friction, {"friction.viscous_coefficient"}, "b v"},
        {Effect::hose_compliance, {"hose_A.bulk_modulus", "hose_B.bulk_modulus"},
         "effective hose bulk modulus (off: rigid pipes, oil modulus)", {"hose_A.bulk_modulus", "hose_B.bulk_modulus"}},
        {Effect::pressure_losses, {"hose_A.flow_coefficient", "hose_B.flow_coefficient"},
         "hose orifices in series with the valve paths of their port (off: lossless lines)"},
        {Effect::internal_leakage, {"cylinder.internal_leakage"}, "C_L (pA - pB) across the piston"},
        {Effect::supply_pressure_drop, {"supply.flow_coefficient"},
         "supply line resistance between pS and the valve P port, in series with the P paths"},
    };
    d.modes = {{"open_loop", {"u", "pS", "pT"}, "valve command u given"},
               {"closed_loop", {"theta_ref", "pS", "pT"}, "P controller on theta, theta_ref given"}};
    d.structure = {{"opening_interpolation",
                    {"monotone_cubic", "linear"},
                    "valve opening tables between their points: monotone cubic (pchip), or straight lines as a "
                    "Simulink 1-D lookup table (models/valve/opening_table.h)"}};
    return d;
  }();
  return d;
}

inline const boom_detail::ParameterIndex& boom_detail::parameter_index() {
  static const ParameterIndex ix = [] {
    const SystemDeclaration& d = BoomSystem::declaration();
    auto at = [&](const std::string& n) { return d.parameter_index(n); };
    ParameterIndex ix{};
    ix.wn = at("valve.natural_frequency");
    ix.zeta = at("valve.damping_ratio");
    ix.delay = at("valve.delay");
    ix.valve = component_parameter_indices(d, "valve", kDirectionalValveFields<double>);
    ix.hose_A = component_parameter_indices(d, "hose_A", kHoseFields<double>);
    ix.hose_B = component_parameter_indices(d, "hose_B", kHoseFields<double>);
    ix.supply = at("supply.flow_coefficient");
    ix.cylinder = component_parameter_indices(d, "cylinder", kDifferentialCylinderFields<double>);
    ix.friction = component_parameter_indices(d, "friction", kFrictionFields<double>);
    ix.arm = component_parameter_indices(d, "arm", kBoomMechanismFields<double>);
    ix.controller = component_parameter_indices(d, "controller", kPControllerFields<double>);
    ix.initial_angle = at("arm.initial_angle");
    return ix;
  }();
  return ix;
}

inline BoomSystem::BoomSystem(const EffectSet& effects, const std::string& mode, const StructureChoices& structure)
    : effects_(effects),
      closed_loop_(declaration().mode(mode).name == "closed_loop"),
      tables_(&report_opening_tables(
          opening_interpolation_from_name(declaration().structure_choice(structure, "opening_interpolation")))) {
  valve_effects_.null_leakage = effects.has(Effect::valve_null_leakage);
  cylinder_effects_.internal_leakage = effects.has(Effect::internal_leakage);
}

template <typename T>
BoomSystem::Components<T> BoomSystem::components(const T* p) const {
  const auto& ix = boom_detail::parameter_index();
  Components<T> c;
  c.valve_dynamics.natural_frequency = p[ix.wn];
  c.valve_dynamics.damping_ratio = p[ix.zeta];
  c.valve_dynamics.delay = p[ix.delay];
  c.valve_dynamics.slew_rate_limit = T(1.0);  // not read: slew limit off
  c.delay = p[ix.delay];
  c.valve = params_from_vector(kDirectionalValveFields<T>, p, ix.valve);
  c.cylinder = params_from_vector(kDifferentialCylinderFields<T>, p, ix.cylinder);
  const bool compliant = effects_.has(Effect::hose_compliance);
  auto hose = [&](const std::array<std::size_t, 3>& i) {
    HoseParams<T> h = params_from_vector(kHoseFields<T>, p, i);
    if (!compliant) h.bulk_modulus = c.cylinder.bulk_modulus;
    return h;
  };
  c.hose_A = hose(ix.hose_A);
  c.hose_B = hose(ix.hose_B);
  c.supply_coefficient = p[ix.supply];
  // Friction terms switched off by their effects (see header): Coulomb off -> Fc = 0; Stribeck off ->
  // Fs = Fc (no drop); viscous off -> b = 0.
  c.friction = params_from_vector(kFrictionFields<T>, p, ix.friction);
  if (!effects_.has(Effect::coulomb_friction)) c.friction.coulomb_force = T(0.0);
  if (!effects_.has(Effect::stribeck_friction)) c.friction.static_force = c.friction.coulomb_force;
  if (!effects_.has(Effect::viscous_friction)) c.friction.viscous_coefficient = T(0.0);
  c.arm = params_from_vector(kBoomMechanismFields<T>, p, ix.arm);
  c.controller = params_from_vector(kPControllerFields<T>, p, ix.controller);
  c.initial_angle = p[ix.initial_angle];
  return c;
}

template <typename T>
BoomSystem::Evaluation<T> BoomSystem::evaluate(const Components<T>& c, const T* s, const T& u_command, const T& spool,
                                               const T& p_S, const T& p_T) const {
  Evaluation<T> e;
  e.u_command = u_command;
  const CylinderKinematics<T> k = cylinder_kinematics(s[kTheta], s[kOmega], c.arm);
  e.y = k.position;
  e.v = k.velocity;
  e.lever = k.lever;
  PortRestrictions<T> lines;
  if (effects_.has(Effect::pressure_losses)) {
    lines.A = c.hose_A.flow_coefficient;
    lines.B = c.hose_B.flow_coefficient;
  }
  if (effects_.has(Effect::supply_pressure_drop)) lines.P = c.supply_coefficient;
  const DirectionalValveFlows<T> f =
      directional_valve_flows(spool, p_S, p_T, s[kPA], s[kPB], c.valve, lines, *tables_, valve_effects_);
  e.q_vA = f.q_A;
  e.q_vB = f.q_B;
  e.q_P = f.q_P;
  e.q_L = internal_leakage_flow(s[kPA], s[kPB], c.cylinder, cylinder_effects_);
  e.F_h = hydraulic_force(s[kPA], s[kPB], c.cylinder);
  e.F_rod = e.F_h + end_stop_force(e.y, e.v, c.cylinder) - friction_force(e.v, c.friction);
  e.torque_sum = cylinder_joint_torque(s[kTheta], e.F_rod, c.arm) + gravity_joint_torque(s[kTheta], c.arm);
  return e;
}

template <typename T>
void BoomSystem::derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* ds) const {
  const Components<T> c = components(p);
  const bool delayed = effects_.has(Effect::transport_delay);
  const T p_S = in(kInPS, t);
  const T p_T = in(kInPT, t);

  // Command and its delay.
  T u_command, u_delayed;
  ds[kPade1] = T(0.0);
  ds[kPade2] = T(0.0);
  if (closed_loop_) {
    u_command = p_controller_output(in(kInThetaRef, t), s[kTheta], c.controller);
    if (delayed) {
      // Pade (2,2): y = u - 2a z2 with b z2' = u - z1 - a z2, z1' = z2; a = D/2, b = D^2/12.
      const T a = T(0.5) * c.delay;
      const T b = (c.delay * c.delay + T(kPadeMinimumDelay * kPadeMinimumDelay)) / T(12.0);
      ds[kPade1] = s[kPade2];
      ds[kPade2] = (u_command - s[kPade1] - a * s[kPade2]) / b;
      u_delayed = u_command - T(2.0) * a * s[kPade2];
    } else {
      u_delayed = u_command;
    }
  } else {
    u_command = in(kInU, t);
    u_delayed = delayed ? in(kInU, T(t - c.delay)) : u_command;
  }
  const T spool_command = valve_command_saturation(u_delayed, kCommandCornerWidth);
  const ValveDynamicsDerivative<T> vd =
      valve_dynamics_derivative(spool_command, s[kSpool], s[kSpoolRate], c.valve_dynamics, valve_dynamics_effects_);
  ds[kSpool] = vd.x_dot;
  ds[kSpoolRate] = vd.v_dot;

  const Evaluation<T> e = evaluate(c, s, u_command, s[kSpool], p_S, p_T);


  // Chamber nodes: capacitance V/B of the chamber plus V_h/B_h of its hose (report eq. of continuity).
  const ChamberVolumes<T> vol = chamber_volumes(e.y, c.cylinder);
  const T C_A = vol.V_A / c.cylinder.bulk_modulus + c.hose_A.volume / c.hose_A.bulk_modulus;
  const T C_B = vol.V_B / c.cylinder.bulk_modulus + c.hose_B.volume / c.hose_B.bulk_modulus;
  ds[kPA] = (e.q_vA - c.cylinder.area_A * e.v - e.q_L) / C_A;
  ds[kPB] = (e.q_vB + c.cylinder.area_B * e.v + e.q_L) / C_B;

  // Arm.
  ds[kTheta] = s[kOmega];
  ds[kOmega] = e.torque_sum / c.arm.arm_inertia;
}

template <typename T>
void BoomSystem::outputs(T t, const T* s, const T* p, const InputSource<T>& in, T* y) const {
  const Components<T> c = components(p);
  const T u_command = closed_loop_ ? p_controller_output(in(kInThetaRef, t), s[kTheta], c.controller) : in(kInU, t);
  const Evaluation<T> e = evaluate(c, s, u_command, s[kSpool], in(kInPS, t), in(kInPT, t));
  y[kOutX] = s[kSpool];
  y[kOutY] = e.y;
  y[kOutV] = e.v;
  y[kOutF] = e.F_h;
  y[kOutPA] = s[kPA];
  y[kOutPB] = s[kPB];
  y[kOutQA] = e.q_vA;
  y[kOutQB] = e.q_vB;
  y[kOutTheta] = s[kTheta];
  y[kOutOmega] = s[kOmega];
  y[kOutU] = e.u_command;
}

template <typename T>
void BoomSystem::equilibrium(const Components<T>& c, const T* z, const T& command_or_ref, const T& p_S, const T& p_T,
                             T* r, T* s) const {
  // Unknowns z = (pA, pB, v or theta). Builds the state and the residuals.
  for (int i = 0; i < kStates; ++i) s[i] = T(0.0);
  s[kPA] = z[0];
  s[kPB] = z[1];
  T u_command;
  if (closed_loop_) {
    s[kTheta] = z[2];
    s[kOmega] = T(0.0);
    u_command = p_controller_output(command_or_ref, s[kTheta], c.controller);
  } else {
    s[kTheta] = c.initial_angle;
    const CylinderKinematics<T> k0 = cylinder_kinematics(s[kTheta], T(1.0), c.arm);  // lever = dL/dtheta
    s[kOmega] = z[2] / k0.lever;
    u_command = command_or_ref;
  }
  const T spool = valve_command_saturation(u_command, kCommandCornerWidth);
  s[kSpool] = spool;
  s[kSpoolRate] = T(0.0);
  s[kPade1] = u_command;  // Pade at rest: z1 = u, z2 = 0 (output = u)
  s[kPade2] = T(0.0);

  // Flows into the chambers that keep dp/dt = 0: A_A v + q_L into A, -(A_B v + q_L) into B.
  const CylinderKinematics<T> k = cylinder_kinematics(s[kTheta], s[kOmega], c.arm);
  const T q_L = internal_leakage_flow(s[kPA], s[kPB], c.cylinder, cylinder_effects_);
  const T q_cA = c.cylinder.area_A * k.velocity + q_L;
  const T q_cB = -(c.cylinder.area_B * k.velocity + q_L);
  const Evaluation<T> e = evaluate(c, s, u_command, spool, p_S, p_T);
  const double q_scale = 1e-4;    // [m^3/s] typical valve flow
  const double tau_scale = 1e4;   // [N m] typical joint torque
  r[0] = (e.q_vA - q_cA) / T(q_scale);
  r[1] = (e.q_vB - q_cB) / T(q_scale);
  r[2] = e.torque_sum / T(tau_scale);
}

template <typename T>
void BoomSystem::initial_state(T t0, const T* params, const InputSource<T>& inputs, T* state) const {
  const T p_S = inputs(kInPS, t0);
  const T p_T = inputs(kInPT, t0);
  const T command_or_ref = closed_loop_ ? inputs(kInThetaRef, t0) : inputs(kInU, t0);
  const Components<T> c = components(params);

  // 1. Damped Newton on doubles.
  const std::size_t n_params = declaration().parameters.size();
  std::vector<double> pd(n_params);
  for (std::size_t i = 0; i < n_params; ++i) pd[i] = scalar_value(params[i]);
  const Components<double> cd = components(pd.data());
  const double pSd = scalar_value(p_S), pTd = scalar_value(p_T), cmd = scalar_value(command_or_ref);
  double sd[kStates];
  auto residual = [&](const Eigen::Vector3d& z) {
    double r[3];
    equilibrium(cd, z.data(), cmd, pSd, pTd, r, sd);
    return Eigen::Vector3d(r[0], r[1], r[2]);
  };
  // Start: both chambers at the null-leakage bridge pressure ~ pT + (pS - pT)/5, at rest.
  const double p_bridge = pTd + 0.2 * (pSd - pTd);
  Eigen::Vector3d z(p_bridge, p_bridge, closed_loop_ ? cmd : 0.0);
  // Unknowns are scaled (Pa, Pa, m/s or rad). Where the equilibrium is not unique (a tight valve
  // without internal leakage leaves pA, pB free along pA A_A - pB A_B = const) the step leaves the
  // free direction alone.
  const Eigen::Vector3d z_scale(1e6, 1e6, closed_loop_ ? 1e-2 : 1e-3);
  const Eigen::Vector3d fd_step(1.0, 1.0, closed_loop_ ? 1e-7 : 1e-8);
  auto scaled_jacobian = [&](const Eigen::Vector3d& at) {
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d zp = at, zm = at;
      zp[j] += fd_step[j];
      zm[j] -= fd_step[j];
      J.col(j) = (residual(zp) - residual(zm)) / (2.0 * fd_step[j]) * z_scale[j];
    }
    return J;
  };
  // G = diag(z_scale) pinv(J_s): the Newton step is dz = -G r. The pseudo-inverse (complete orthogonal
  // decomposition, pivots below 1e-12 of the largest dropped) is the exact inverse for a regular J_s
  // and leaves the free direction of a non-unique equilibrium untouched.
  auto step_matrix = [&](const Eigen::Vector3d& at) {
    Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix3d> cod(scaled_jacobian(at));
    cod.setThreshold(1e-12);
    const Eigen::Matrix3d G = z_scale.asDiagonal() * cod.pseudoInverse();
    return G;
  };
  Eigen::Vector3d r = residual(z);
  for (int it = 0; it < 100 && r.norm() > 1e-13; ++it) {
    const Eigen::Vector3d dz = -step_matrix(z) * r;
    double lambda = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 30 && !improved; ++ls, lambda *= 0.5) {
      const Eigen::Vector3d trial = z + lambda * dz;
      const Eigen::Vector3d rt = residual(trial);
      if (rt.allFinite() && rt.norm() < (1.0 - 1e-4 * lambda) * r.norm()) {
        z = trial;
        r = rt;
        improved = true;
      }
    }
    if (!improved) break;  // no descent: keep the best point (equilibrium_residual reports the quality)
  }

  // 2. One Newton correction in T at the converged point: z_T = z - G r_T(z). Its value is z (r = 0);
  //    its derivative is -J^-1 dr/dparams, the implicit-function derivative of the equilibrium.
  const Eigen::Matrix3d G = step_matrix(z);
  T zt[3] = {T(z[0]), T(z[1]), T(z[2])};
  T rt[3];
  T scratch[kStates];
  equilibrium(c, zt, command_or_ref, p_S, p_T, rt, scratch);
  T zc[3];
  for (int i = 0; i < 3; ++i) {
    zc[i] = zt[i];
    for (int j = 0; j < 3; ++j) zc[i] -= T(G(i, j)) * rt[j];
  }
  T rc[3];
  equilibrium(c, zc, command_or_ref, p_S, p_T, rc, state);
}

inline double BoomSystem::equilibrium_residual(const double* state, const double* params, const InputTable& inputs,
                                               double t0) const {
  // The largest |state derivative| / scale at the given state: 0 for an exact static equilibrium.
  InputSource<double> in(inputs);
  double ds[kStates];
  derivatives(t0, state, params, in, ds);
  double worst = 0.0;
  const auto& states = declaration().states;
  for (int i = 0; i < kStates; ++i) {
    if (i == kTheta && !closed_loop_) continue;  // open loop: the arm may creep at constant speed
    worst = std::max(worst, std::abs(ds[i]) / states[i].scale);
  }
  return worst;
}

static_assert(check_system<BoomSystem>());

}  // namespace hydroid
