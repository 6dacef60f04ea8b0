#include "tests/reference/actuator_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tests/reference/regularisation.h"
#include "tests/reference/rig_selection.h"

namespace hydroid::reference {

const std::vector<std::string>& ActuatorReference::supported_effects() {
  static const std::vector<std::string> effects{
      "transport_delay",  "slew_rate_limit",  "valve_overlap",    "valve_null_leakage",
      "pressure_losses",  "internal_leakage", "cross_port_bleed", "coulomb_friction",
      "viscous_friction", "mount_compliance", "supply_pressure_drop"};
  return effects;
}

std::map<std::string, double> ActuatorReference::nominal_values() {
  return {
      {"valve.natural_frequency", 942.5},
      {"valve.damping_ratio", 0.7},
      {"valve.delay", 1.0e-3},
      {"valve.slew_rate_limit", 700.0},
      // The rig's valve and oil (what the baseline fits: 7.5 % and 11 % off hydroid's starts).
      {"valve.flow_coefficient", 4.3e-6},
      {"valve.overlap", 0.02},
      {"valve.null_opening", 1.0e-3},
      {"valve.body_coefficient", 3.78e-6},
      {"manifold.flow_coefficient", 2.52e-6},
      {"supply.return_pressure", 5.0e5},
      {"cylinder.piston_area", 127e-4},
      {"cylinder.half_volume", 720e-6},  // this rig's data sheet (hydroid's default 700 cm^3)
      {"cylinder.bulk_modulus", 1.25e9},
      {"cylinder.leakage_coefficient", 11.9e-12},
      {"cylinder.bleed_coefficient", 6.3e-8},
      {"cylinder.minimum_volume", 70e-6},
      {"cylinder.cavitation_pressure", 0.0},
      {"mount.stiffness", 1.5e9},
      {"mount.damping", 3.0e4},
      {"mount.body_mass", 800.0},
      {"piston.mass", 150.0},
      {"pushrod.stiffness", 2.0e9},
      {"pushrod.damping", 4.0e4},
      {"table.mass_share", 11800.0},  // this rig's data sheet (hydroid's default 11500 kg)
      {"supply.pressure", 275e5},
      {"accumulator.volume", 0.1 / 7.0},
      {"accumulator.precharge_pressure", 180e5},
      {"accumulator.polytropic_index", 1.6},
      {"pump.flow", 0.01 / 7.0},
      {"friction.coulomb_force", 500.0},
      {"friction.viscous_coefficient", 2000.0},
  };
}

ActuatorReference::ActuatorReference(const std::map<std::string, double>& values,
                                     const std::set<std::string>& effects)
    : values_(with_values("ActuatorReference", nominal_values(), values)) {
  check_effects("ActuatorReference", effects, supported_effects());
  auto on = [&](const char* e) { return effects.count(e) != 0; };
  auto v = [&](const char* name) { return values_.at(name); };
  wn_ = v("valve.natural_frequency");
  zeta_ = v("valve.damping_ratio");
  delay_ = on("transport_delay") ? v("valve.delay") : 0.0;
  slew_on_ = on("slew_rate_limit");
  slew_ = v("valve.slew_rate_limit");
  overlap_on_ = on("valve_overlap");
  L_ = v("valve.overlap");
  x_n_ = on("valve_null_leakage") ? v("valve.null_opening") : 0.0;
  losses_on_ = on("pressure_losses");
  K_loss_ = 1.0 / std::sqrt(1.0 / std::pow(v("valve.body_coefficient"), 2) +
                            1.0 / std::pow(v("manifold.flow_coefficient"), 2));  // eqs. (14)-(15)
  Kv_ = v("valve.flow_coefficient");
  Pr_ = v("supply.return_pressure");
  A_ = v("cylinder.piston_area");
  V_ = v("cylinder.half_volume");
  B_ = v("cylinder.bulk_modulus");
  Cl_ = on("internal_leakage") ? v("cylinder.leakage_coefficient") : 0.0;
  Cb_ = on("cross_port_bleed") ? v("cylinder.bleed_coefficient") : 0.0;
  v_min_ = v("cylinder.minimum_volume");
  p_c_ = v("cylinder.cavitation_pressure");
  mount_on_ = on("mount_compliance");
  Km_ = v("mount.stiffness");
  Cm_ = v("mount.damping");
  Mc_ = v("mount.body_mass");
  Mp_ = v("piston.mass");
  Kp_ = mount_on_ ? v("pushrod.stiffness") : kStiffPushrodStiffness;
  Cp_ = mount_on_ ? v("pushrod.damping") : kStiffPushrodDamping;
  Mt_ = v("table.mass_share");
  supply_on_ = on("supply_pressure_drop");
  Ps_ = v("supply.pressure");
  Vs_ = v("accumulator.precharge_pressure") * v("accumulator.volume") / Ps_;  // eq. (21)
  n_ = v("accumulator.polytropic_index");
  Qp_ = v("pump.flow");
  Fc_ = on("coulomb_friction") ? v("friction.coulomb_force") : 0.0;
  b_ = on("viscous_friction") ? v("friction.viscous_coefficient") : 0.0;
}

std::vector<double> ActuatorReference::state_scales() const {
  return {1.0, 100.0, 1e7, 1e7, 1e-4, 1e-2, 0.05, 0.5, 0.05, 0.5, 0.05, 0.5, 0.01};
}

std::vector<std::string> ActuatorReference::output_names() const {
  return {"y", "v", "a", "pA", "pB", "F", "x", "qA", "qB", "pS"};
}

double ActuatorReference::effective_opening(double x) const {
  if (!overlap_on_) return x;
  const double a = std::abs(x), inner = 0.25 * L_, outer = 0.75 * L_;
  double xv = 0.0;
  if (a >= outer)
    xv = a - 0.5 * L_;
  else if (a > inner)
    xv = (a - inner) * (a - inner) / L_;  // value L/4 and slope 1 at 3L/4: C^1
  return std::copysign(xv, x);
}

double ActuatorReference::accumulator_pressure(double va) const { return Ps_ * std::pow(Vs_ / va, n_); }  // eq. (20)

ActuatorReference::ValveFlows ActuatorReference::valve_flows(double x, double pa, double p1, double p2) const {
  const double xv = effective_opening(x);
  const double a = std::hypot(std::max(xv, 0.0), x_n_);   // lands P->1, 2->T
  const double b = std::hypot(std::max(-xv, 0.0), x_n_);  // lands 1->T, P->2
  const double Ka = Kv_ * a, Kb = Kv_ * b, d = kOrificeCore;
  auto phi = [d](double dp) { return turbulent_root(dp, d); };
  auto slope = [d](double dp) { return turbulent_root_slope(dp, d); };
  ValveFlows f{};
  if (!losses_on_) {
    f.pv1 = p1;
    f.pv2 = p2;
  } else {
    // Junction pressure of each port: valve flow = loss flow (eqs. 10-15). g is strictly decreasing
    // in pv and changes sign on [lo, hi]: Newton, falling back to bisection outside the bracket.
    // Started at the cylinder pressure (the loss drop is small against the valve's), stopped when the
    // step is below 1e-12 of the pressure range (Newton converges quadratically near the root).
    auto junction = [&](auto g, auto dg, double start, double lo, double hi) {
      const double tolerance = 1e-12 * (hi - lo);
      double pv = start;
      for (int it = 0; it < 100; ++it) {
        const double r = g(pv);
        if (r == 0.0) return pv;
        if (r > 0.0) lo = pv; else hi = pv;
        double next = pv - r / dg(pv);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - pv) < tolerance) return next;
        pv = next;
      }
      return pv;
    };
    const double lo = std::min({p1, p2, pa, Pr_}) - 1.0, hi = std::max({p1, p2, pa, Pr_}) + 1.0;
    f.pv1 = junction([&](double pv) { return Ka * phi(pa - pv) - Kb * phi(pv - Pr_) - K_loss_ * phi(pv - p1); },
                     [&](double pv) { return -Ka * slope(pa - pv) - Kb * slope(pv - Pr_) - K_loss_ * slope(pv - p1); },
                     p1, lo, hi);
    f.pv2 = junction([&](double pv) { return K_loss_ * phi(p2 - pv) - Ka * phi(pv - Pr_) + Kb * phi(pa - pv); },
                     [&](double pv) { return -K_loss_ * slope(p2 - pv) - Ka * slope(pv - Pr_) - Kb * slope(pa - pv); },
                     p2, lo, hi);
  }
  f.q1 = Ka * phi(pa - f.pv1) - Kb * phi(f.pv1 - Pr_);
  f.q2 = Ka * phi(f.pv2 - Pr_) - Kb * phi(pa - f.pv2);
  f.q_s = Ka * phi(pa - f.pv1) + Kb * phi(pa - f.pv2);
  return f;
}

struct ActuatorReference::Evaluation {
  double u, pa, p1, p2, x_dot, v_dot, p1_dot, p2_dot, va_dot, f_net, y_c, y_c_dot;
  double accel[4];  // ym, ya, yr, yt
  ValveFlows flows;
  double f_table;
};

ActuatorReference::Evaluation ActuatorReference::evaluate(const double* s) const {
  Evaluation e{};
  e.u = held_command(delay_);
  // Valve dynamics, paper Fig. 7: lag state v, slew clamp (a), end stops (b).
  e.v_dot = wn_ * wn_ * (e.u - s[kX]) - 2.0 * zeta_ * wn_ * s[kLag];
  const double v_s = slew_on_ ? std::clamp(s[kLag], -slew_, slew_) : s[kLag];
  e.x_dot = v_s > 0.0 ? v_s * linear_gate(1.0 - s[kX], kSpoolStopWidth) : v_s * linear_gate(s[kX] + 1.0, kSpoolStopWidth);
  // Supply.
  e.pa = supply_on_ ? accumulator_pressure(s[kVa]) : Ps_;
  // Cylinder, eqs. (1)-(6). The pressure states are not bounded: below the cavitation pressure p_c
  // a state stands for a cavity of volume v (p_c - p) / B that the inflow refills first; flows,
  // force and the transducers see the physical pressure max(p, p_c).
  e.p1 = std::max(s[kP1], p_c_);
  e.p2 = std::max(s[kP2], p_c_);
  const double p1 = e.p1, p2 = e.p2;
  e.flows = valve_flows(s[kX], e.pa, p1, p2);
  e.y_c = s[kYa] - s[kYm];
  e.y_c_dot = s[kYaDot] - s[kYmDot];
  const double v1 = std::max(V_ + A_ * e.y_c, v_min_), v2 = std::max(V_ - A_ * e.y_c, v_min_);
  const double q_l = Cl_ * (p1 - p2) + Cb_ * turbulent_root(p1 - p2, kOrificeCore);
  e.p1_dot = B_ / v1 * (e.flows.q1 - A_ * e.y_c_dot - q_l);
  e.p2_dot = B_ / v2 * (A_ * e.y_c_dot + q_l - e.flows.q2);
  e.va_dot = supply_on_ ? e.flows.q_s - Qp_ + kReliefGain * std::max(e.pa - Ps_, 0.0) : 0.0;  // eq. (22) + relief
  // Mechanics, eqs. (25)-(27) with the pushrod's mass between two half-springs.
  const double friction = Fc_ * friction_sign(e.y_c_dot, kFrictionWidth) + b_ * e.y_c_dot;
  e.f_net = (p1 - p2) * A_ - friction;
  const double f_rod = 2.0 * Kp_ * (s[kYa] - s[kYr]) + 2.0 * Cp_ * (s[kYaDot] - s[kYrDot]);
  e.f_table = 2.0 * Kp_ * (s[kYr] - s[kYt]) + 2.0 * Cp_ * (s[kYrDot] - s[kYtDot]);
  e.accel[0] = mount_on_ ? (-e.f_net - Km_ * s[kYm] - Cm_ * s[kYmDot]) / Mc_ : 0.0;
  e.accel[1] = (e.f_net - f_rod) / Mp_;
  e.accel[2] = (f_rod - e.f_table) / kPushrodMass;
  e.accel[3] = e.f_table / Mt_;
  return e;
}

void ActuatorReference::evaluate_into(const double* s, double* ds, double* out) const {
  const Evaluation e = evaluate(s);
  if (ds != nullptr) {
    ds[kX] = e.x_dot;
    ds[kLag] = e.v_dot;
    ds[kP1] = e.p1_dot;
    ds[kP2] = e.p2_dot;
    ds[kYm] = mount_on_ ? s[kYmDot] : 0.0;
    ds[kYmDot] = e.accel[0];
    ds[kYa] = s[kYaDot];
    ds[kYaDot] = e.accel[1];
    ds[kYr] = s[kYrDot];
    ds[kYrDot] = e.accel[2];
    ds[kYt] = s[kYtDot];
    ds[kYtDot] = e.accel[3];
    ds[kVa] = e.va_dot;
  }
  if (out != nullptr) {
    // The transducers read the physical pressures (a state below p_c is a cavity, see evaluate).
    const double values[] = {e.y_c,     e.y_c_dot, e.accel[1], e.p1,       e.p2,
                             e.f_table, s[kX],     e.flows.q1, e.flows.q2, e.pa};
    std::copy(std::begin(values), std::end(values), out);
  }
}

void ActuatorReference::derivatives(double, const double* s, double* ds) const { evaluate_into(s, ds, nullptr); }

void ActuatorReference::outputs(double, const double* s, double* out) const { evaluate_into(s, nullptr, out); }

void ActuatorReference::derivatives_and_outputs(double, const double* s, double* ds, double* out) const {
  evaluate_into(s, ds, out);
}

std::vector<double> ActuatorReference::rest_state() const {
  if (held_command(0.0) != 0.0)
    throw std::invalid_argument("ActuatorReference: the command must start at 0 (the rig starts at rest)");
  std::vector<double> s(kStates, 0.0);
  // Symmetric valve at null: the bridge p1 = p2 = (pa + Pr)/2 carries no flow to the chambers; the
  // supply pays the null leakage q_s0, and the relief dumps Qp - q_s0 at pa = Ps + (Qp - q_s0)/K_r.
  double pa = Ps_;
  for (int it = 0; it < 50; ++it) {
    const double p_mid = 0.5 * (pa + Pr_);
    const double q_s0 = valve_flows(0.0, pa, p_mid, p_mid).q_s;
    const double next = supply_on_ ? Ps_ + std::max(Qp_ - q_s0, 0.0) / kReliefGain : Ps_;
    if (std::abs(next - pa) < 1e-9) break;
    pa = next;
  }
  s[kP1] = s[kP2] = 0.5 * (pa + Pr_);
  s[kVa] = Vs_ * std::pow(Ps_ / pa, 1.0 / n_);
  return s;
}

}  // namespace hydroid::reference
