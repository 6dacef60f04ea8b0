#pragma once
// The `table` system: the six-axis shaking table of the paper (Fig. 1, Fig. 13): seven actuators of
// the `actuator` system's form (models/systems/actuator.h), sharing one accumulator and the table's
// rigid-body dynamics, with the linearised mechanics of Sec. 3.4 (eqs. (34)-(39)) and gravity.
//
//   u1..u7 --> 7 x [valve dynamics, servovalve, losses, cylinder, mount, piston, pushrod] --ft_i-->
//              f~ = J^T ft (34),  y~'' = M^-1 (f~ - W e_z) (35),  yt = J y~ (36)  --> table pose y~
//   all valves draw from one accumulator: va' = sum_i q_si - q_p (22)
//
// Actuators 1-4 vertical, 5, 6 along x, 7 along y; joint coordinates, J (eq. 38, about the centroid)
// and M (eq. 39): models/mechanics/table_geometry.h. All seven actuators share one parameter set
// (Table 2 gives actuator 5's; the paper's vertical actuators are assumed identical).
//
// States: per actuator i = 1..7 (8 each, in this order): x_i, valve.v_i, pA_i, pB_i, mount.ym_i,
//   mount.ym_dot_i, piston.ya_i, piston.ya_dot_i; then the table pose y~ = [yx yy yz jx jy jz] and its
//   rate (12), then accumulator.va. Names: "x1", "valve.v1", "pA1", ..., "table.yx", "table.jz_dot", ...
// Inputs: u1..u7 (valve commands).
// Outputs: per actuator y_i (LVDT), a_i (piston acceleration), pA_i, pB_i, F_i (load cell = pushrod
//   force); the table pose table.yx .. table.jz and accelerations table.ax .. table.az_rot; pS.
// Parameters: the actuator system's list with table.mass_share replaced by table.mass (the full
//   23 t; each actuator's share follows from J and M), then table.inertia_xx/yy/zz,
//   table.vertical_spacing (Lv), table.horizontal_spacing (Lh), table.gravity. The accumulator and
//   pump defaults are the whole table's (100 l, 600 l/min; assumed).
// Effects: as the actuator system. mount_compliance off: rigid mounts and pushrods; the piston masses
//   then move with the table: (M + Mp J^T J) y~'' = J^T f_net - W e_z.
// Gravity acts on the table only (the piston and body masses' weight is carried by their own
//   supports in this linear model, and is not modelled).
// Consistent initial state (u_i(t0) = 0 in practice): each actuator in the steady motion of
//   ActuatorSystem::steady_motion carrying its static load (W/4 on each vertical actuator, 0 on the
//   horizontal ones: the centroid lies at the centre of the vertical actuators), the table pose 0 with
//   the rate J^+ w (the vertical actuators creep at the leakage velocity when the valves are closed),
//   the mounts and pushrods deflected by their static forces, the accumulator full. For non-zero
//   commands the seven steady velocities are in general incompatible with a rigid table (7 rows, 6
//   DOF); the least-squares table rate is used then and a short transient follows.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "models/mechanics/table_geometry.h"
#include "models/systems/actuator.h"

namespace hydroid {

class TableSystem {
 public:
  static constexpr int kActuators = 7;
  static constexpr int kPerActuator = 8;  ///< x, valve.v, pA, pB, ym, ym_dot, ya, ya_dot
  enum ActuatorState { kX, kLag, kP1, kP2, kYm, kYmDot, kYa, kYaDot };
  static constexpr int kPose = kActuators * kPerActuator;  ///< first of the 6 pose states
  static constexpr int kPoseRate = kPose + 6;
  static constexpr int kVa = kPoseRate + 6;
  static constexpr int kStates = kVa + 1;
  enum ActuatorOutput { kOutY, kOutA, kOutPA, kOutPB, kOutF };
  static constexpr int kPerActuatorOutputs = 5;
  static constexpr int kOutPose = kActuators * kPerActuatorOutputs;
  static constexpr int kOutPoseAcc = kOutPose + 6;
  static constexpr int kOutPS = kOutPoseAcc + 6;
  static constexpr int kOutputs = kOutPS + 1;
  /// Parameters: the actuator's (index ActuatorSystem::k..., with kMt = table.mass), then these.
  enum TableParameter { kIxx = ActuatorSystem::kParameters, kIyy, kIzz, kLv, kLh, kGravity, kParameters };

  static const SystemDeclaration& declaration();

  explicit TableSystem(const EffectSet& effects);

  template <typename T>
  void derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* state_dot) const;
  template <typename T>
  void outputs(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out) const;
  /// Both from one evaluation (models/system/system.h: the optional member simulate_rk4 uses).
  template <typename T>
  void outputs_and_derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out,
                               T* state_dot) const;
  template <typename T>
  void initial_state(T t0, const T* params, const InputSource<T>& inputs, T* state) const;

 private:
  template <typename T>
  void evaluate(T t, const T* s, const T* p, const InputSource<T>& in, std::array<T, kStates>* ds,
                std::array<T, kActuators>* y_c, std::array<T, kActuators>* p1, std::array<T, kActuators>* p2,
                std::array<T, kActuators>* ft, std::array<T, kActuators>* piston_acc, Vector6<T>* pose_acc,
                T* pa) const;

  EffectSet effects_;
  ActuatorSystem actuator_;  ///< component assembly and effects shared with the single actuator
};

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

inline const SystemDeclaration& TableSystem::declaration() {
  static const SystemDeclaration d = [] {
    const SystemDeclaration& a = ActuatorSystem::declaration();
    SystemDeclaration d;
    d.name = "table";
    d.description = "six-axis shaking table (Plummer 2008): seven actuators, shared accumulator, rigid table "
                    "with linearised kinematics (J, M), gravity";
    for (int i = 1; i <= kActuators; ++i) {
      const std::string n = std::to_string(i);
      for (int k = 0; k < kPerActuator; ++k) {
        StateInfo s = a.states[k];
        s.name = s.name + n;
        s.description += " (actuator " + n + ")";
        d.states.push_back(s);
      }
    }
    const char* pose[6] = {"yx", "yy", "yz", "jx", "jy", "jz"};
    const char* pose_unit[6] = {"m", "m", "m", "rad", "rad", "rad"};
    for (int k = 0; k < 6; ++k)
      d.states.push_back({std::string("table.") + pose[k], pose_unit[k], 0.05, "table pose about the centroid"});
    for (int k = 0; k < 6; ++k)
      d.states.push_back({std::string("table.") + pose[k] + "_dot", std::string(pose_unit[k]) + "/s", 0.5,
                          "table pose rate"});
    d.states.push_back(a.states[ActuatorSystem::kVa]);
    for (int i = 1; i <= kActuators; ++i)
      d.inputs.push_back({"u" + std::to_string(i), "1", "valve command of actuator " + std::to_string(i)});
    for (int i = 1; i <= kActuators; ++i) {
      const std::string n = std::to_string(i);
      d.outputs.push_back({"y" + n, "m", "LVDT of actuator " + n});
      d.outputs.push_back({"a" + n, "m/s^2", "piston acceleration of actuator " + n});
      d.outputs.push_back({"pA" + n, "Pa", "chamber 1 pressure of actuator " + n});
      d.outputs.push_back({"pB" + n, "Pa", "chamber 2 pressure of actuator " + n});
      d.outputs.push_back({"F" + n, "N", "load cell of actuator " + n + " (pushrod force)"});
    }
    for (int k = 0; k < 6; ++k)
      d.outputs.push_back({std::string("table.") + pose[k], pose_unit[k], "table pose"});
    const char* acc[6] = {"ax", "ay", "az", "ajx", "ajy", "ajz"};
    for (int k = 0; k < 6; ++k)
      d.outputs.push_back({std::string("table.") + acc[k], std::string(pose_unit[k]) + "/s^2", "table acceleration"});
    d.outputs.push_back({"pS", "Pa", "supply pressure (accumulator)"});

    d.parameters = a.parameters;
    ParameterInfo mass = kTableParameters[0];
    mass.name = persistent_name("table.mass");
    d.parameters[ActuatorSystem::kMt] = mass;
    d.parameters[ActuatorSystem::kV0].default_value = d.parameters[ActuatorSystem::kV0].scale = 0.1;
    d.parameters[ActuatorSystem::kV0].source = "paper eq. (21); value assumed (100 l)";
    d.parameters[ActuatorSystem::kQp].default_value = d.parameters[ActuatorSystem::kQp].scale = 0.01;
    d.parameters[ActuatorSystem::kQp].source = "paper eqs. (23)-(24); value assumed (600 l/min)";
    const char* names[5] = {"table.inertia_xx", "table.inertia_yy", "table.inertia_zz", "table.vertical_spacing",
                            "table.horizontal_spacing"};
    const int rows[5] = {1, 2, 3, 5, 6};
    for (int k = 0; k < 5; ++k) {
      ParameterInfo r = kTableParameters[rows[k]];
      r.name = persistent_name(names[k]);
      d.parameters.push_back(r);
    }
    d.parameters.push_back({"table.gravity", "g", "m/s^2", 9.81, 0.0, 10.0, 9.81, "standard gravity",
                            "gravity acting on the table (0: no weight)"});
    d.effects = a.effects;
    for (auto& e : d.effects) {
      if (e.effect == Effect::mount_compliance) {
        e.description = "mount and pushrod compliance of every actuator, eqs. (25)-(28); off: rigid, piston "
                        "masses move with the table";
      }
    }
    return d;
  }();
  return d;
}

inline TableSystem::TableSystem(const EffectSet& effects) : effects_(effects), actuator_(effects) {}

template <typename T>
void TableSystem::evaluate(T t, const T* s, const T* p, const InputSource<T>& in, std::array<T, kStates>* ds,
                           std::array<T, kActuators>* y_c, std::array<T, kActuators>* p1,
                           std::array<T, kActuators>* p2, std::array<T, kActuators>* ft,
                           std::array<T, kActuators>* piston_acc, Vector6<T>* pose_acc, T* pa) const {
  using A = ActuatorSystem;
  const auto c = actuator_.components(p);
  TableParams<T> table{};
  table.mass = p[A::kMt];
  table.inertia_xx = p[kIxx];
  table.inertia_yy = p[kIyy];
  table.inertia_zz = p[kIzz];
  table.vertical_spacing = p[kLv];
  table.horizontal_spacing = p[kLh];
  const TableJacobian<T> J = table_jacobian_eq38(p[kLv], p[kLh]);
  Vector6<T> pose, pose_rate;
  for (int k = 0; k < 6; ++k) {
    pose(k) = s[kPose + k];
    pose_rate(k) = s[kPoseRate + k];
  }
  const Vector7<T> yt = J * pose, yt_dot = J * pose_rate;  // eq. (36)

  const bool delayed = effects_.has(Effect::transport_delay);
  const bool accumulator = effects_.has(Effect::supply_pressure_drop);
  const bool compliant = effects_.has(Effect::mount_compliance);
  *pa = accumulator ? accumulator_pressure(s[kVa], c.supply) : c.supply.supply_pressure;
  T q_supply = T(0.0);
  std::array<T, kActuators> f_net;
  Vector7<T> ft_vec;
  for (int i = 0; i < kActuators; ++i) {
    const T* a = s + i * kPerActuator;
    T* da = ds->data() + i * kPerActuator;
    const T u = in(static_cast<std::size_t>(i), delayed ? T(t - c.valve_dynamics.delay) : t);
    const ValveDynamicsDerivative<T> vd =
        valve_dynamics_derivative(u, a[kX], a[kLag], c.valve_dynamics, actuator_.valve_dynamics_effects());
    (*p1)[i] = physical_pressure(a[kP1], c.cylinder, actuator_.cylinder_effects());
    (*p2)[i] = physical_pressure(a[kP2], c.cylinder, actuator_.cylinder_effects());
    const ServovalveFlows<T> f = servovalve_flows(a[kX], *pa, (*p1)[i], (*p2)[i], c.valve, actuator_.valve_effects());
    q_supply += f.q_supply;
    // Rigid mounting/pushrod: ym = 0 and ya = yt (the states mirror that).
    const T ym = compliant ? a[kYm] : T(0.0);
    const T ym_dot = compliant ? a[kYmDot] : T(0.0);
    const T ya = compliant ? a[kYa] : T(yt(i));
    const T ya_dot = compliant ? a[kYaDot] : T(yt_dot(i));
    (*y_c)[i] = ya - ym;
    const T y_c_dot = ya_dot - ym_dot;
    const std::array<T, 2> pdot = cylinder_pressure_derivatives(f.q1, f.q2, (*y_c)[i], y_c_dot, a[kP1], a[kP2],
                                                                 c.cylinder, actuator_.cylinder_effects());
    const T friction =
        c.coulomb_force * smooth_sign(y_c_dot, A::kFrictionVelocityWidth) + c.viscous_coefficient * y_c_dot;
    f_net[i] = hydraulic_force(a[kP1], a[kP2], c.cylinder, actuator_.cylinder_effects()) - friction;
    da[kX] = vd.x_dot;
    da[kLag] = vd.v_dot;
    da[kP1] = pdot[0];
    da[kP2] = pdot[1];
    if (compliant) {
      const ActuatorMechanicsState<T> m{ym, ym_dot, ya, ya_dot, T(yt(i)), T(yt_dot(i))};
      (*ft)[i] = pushrod_force(m, c.mechanics);
      ft_vec(i) = (*ft)[i];
      const ActuatorMechanicsState<T> md = actuator_mechanics_derivative(m, f_net[i], T(0.0), c.mechanics, true);
      da[kYm] = md[0];
      da[kYmDot] = md[1];
      da[kYa] = md[2];
      da[kYaDot] = md[3];
      (*piston_acc)[i] = md[3];
    }
  }
  const T weight = table.mass * p[kGravity];
  if (compliant) {
    *pose_acc = table_acceleration(ft_vec, J, table);  // eqs. (34)-(35)
    (*pose_acc)(2) -= p[kGravity];
  } else {
    // (M + Mp J^T J) y~'' = J^T f_net - W e_z: pistons move with the table.
    Vector7<T> fn;
    for (int i = 0; i < kActuators; ++i) fn(i) = f_net[i];
    Matrix6<T> M = table_mass_matrix(table) + c.mechanics.piston_mass * J.transpose() * J;
    Vector6<T> rhs = J.transpose() * fn;
    rhs(2) -= weight;
    *pose_acc = M.partialPivLu().solve(rhs);
    const Vector7<T> ya_ddot = J * (*pose_acc);
    for (int i = 0; i < kActuators; ++i) {
      T* da = ds->data() + i * kPerActuator;
      da[kYm] = T(0.0);
      da[kYmDot] = T(0.0);
      da[kYa] = yt_dot(i);
      da[kYaDot] = ya_ddot(i);
      (*piston_acc)[i] = ya_ddot(i);
      (*ft)[i] = f_net[i] - c.mechanics.piston_mass * ya_ddot(i);  // eq. (27)
    }
  }
  for (int k = 0; k < 6; ++k) {
    (*ds)[kPose + k] = pose_rate(k);
    (*ds)[kPoseRate + k] = (*pose_acc)(k);
  }
  (*ds)[kVa] = accumulator ? accumulator_volume_derivative(s[kVa], q_supply, c.supply) : T(0.0);
}

template <typename T>
void TableSystem::derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* ds) const {
  std::array<T, kStates> d;
  std::array<T, kActuators> y_c, p1, p2, ft, acc;
  Vector6<T> pose_acc;
  T pa;
  evaluate(t, s, p, in, &d, &y_c, &p1, &p2, &ft, &acc, &pose_acc, &pa);
  for (int i = 0; i < kStates; ++i) ds[i] = d[i];
}

template <typename T>
void TableSystem::outputs(T t, const T* s, const T* p, const InputSource<T>& in, T* out) const {
  T ds[kStates];
  outputs_and_derivatives(t, s, p, in, out, ds);
}

template <typename T>
void TableSystem::outputs_and_derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* out,
                                          T* ds) const {
  std::array<T, kStates> d;
  std::array<T, kActuators> y_c, p1, p2, ft, acc;
  Vector6<T> pose_acc;
  T pa;
  evaluate(t, s, p, in, &d, &y_c, &p1, &p2, &ft, &acc, &pose_acc, &pa);
  for (int i = 0; i < kStates; ++i) ds[i] = d[i];
  for (int i = 0; i < kActuators; ++i) {
    T* o = out + i * kPerActuatorOutputs;
    o[kOutY] = y_c[i];
    o[kOutA] = acc[i];
    o[kOutPA] = p1[i];
    o[kOutPB] = p2[i];
    o[kOutF] = ft[i];
  }
  for (int k = 0; k < 6; ++k) {
    out[kOutPose + k] = s[kPose + k];
    out[kOutPoseAcc + k] = pose_acc(k);
  }
  out[kOutPS] = pa;
}

template <typename T>
void TableSystem::initial_state(T t0, const T* p, const InputSource<T>& in, T* s) const {
  using A = ActuatorSystem;
  const auto c = actuator_.components(p);
  const bool compliant = effects_.has(Effect::mount_compliance);
  const TableJacobian<T> J = table_jacobian_eq38(p[kLv], p[kLh]);
  // Static loads: the weight shared by the four vertical actuators (J rows 1-4, symmetric about the
  // centroid); none on the horizontal ones.
  const T vertical_load = p[A::kMt] * p[kGravity] / T(4.0);
  Vector7<T> w;
  for (int i = 0; i < kActuators; ++i) {
    T* a = s + i * kPerActuator;
    const T u0 = in(static_cast<std::size_t>(i), t0);
    T x0 = u0;
    if (u0 > T(1.0)) x0 = T(1.0);
    if (u0 < T(-1.0)) x0 = T(-1.0);
    const T load = i < 4 ? vertical_load : T(0.0);
    const std::array<T, 3> z = actuator_.steady_motion(p, x0, load);
    a[kX] = x0;
    a[kLag] = c.valve_dynamics.natural_frequency * (u0 - x0) / (T(2.0) * c.valve_dynamics.damping_ratio);
    a[kP1] = z[0];
    a[kP2] = z[1];
    // Static deflections: body -f_net/Km (f_net = load at steady motion), pushrod load/Kp.
    a[kYm] = compliant ? T(-load / c.mechanics.mount_stiffness) : T(0.0);
    a[kYmDot] = T(0.0);
    a[kYa] = compliant ? T(load / c.mechanics.pushrod_stiffness) : T(0.0);
    a[kYaDot] = z[2];
    w(i) = z[2];
  }
  // Table rate: least squares J pose_rate = w (exact when the commands are compatible, e.g. all 0).
  const Vector6<T> rate = (J.transpose() * J).partialPivLu().solve(J.transpose() * w);
  for (int k = 0; k < 6; ++k) {
    s[kPose + k] = T(0.0);
    s[kPoseRate + k] = rate(k);
  }
  if (!compliant) {
    const Vector7<T> yt_dot = J * rate;
    for (int i = 0; i < kActuators; ++i) s[i * kPerActuator + kYaDot] = yt_dot(i);
  }
  s[kVa] = full_gas_volume(c.supply);
}

static_assert(check_system<TableSystem>());

}  // namespace hydroid
