#include "tests/reference/boom_reference.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tests/reference/regularisation.h"
#include "tests/reference/rig_selection.h"

namespace hydroid::reference {

const std::vector<std::string>& BoomReference::supported_effects() {
  static const std::vector<std::string> effects{
      "transport_delay",  "valve_null_leakage", "coulomb_friction", "stribeck_friction",   "viscous_friction",
      "hose_compliance",  "pressure_losses",    "internal_leakage", "supply_pressure_drop"};
  return effects;
}

std::map<std::string, double> BoomReference::nominal_values() {
  return {
      // Valve dynamics (report: D = 0.03 s, omega = 40.5 rad/s, eta = 0.989).
      {"valve.natural_frequency", 40.5},
      {"valve.damping_ratio", 0.989},
      {"valve.delay", 0.03},
      // Flow paths: the rig's P->A and P->B nominal flows are 5 % and 4 % off hydroid's default
      // (what the baseline fits); A->T, B->T as the default (40 l/min at 5 bar).
      {"valve.nominal_flow_PA", 7.0e-4},
      {"valve.nominal_flow_PB", 6.4e-4},
      {"valve.nominal_flow_AT", 6.667e-4},
      {"valve.nominal_flow_BT", 6.667e-4},
      // Null leakage: the report tables' floors.
      {"valve.null_leakage_PA", 5.86e-4},
      {"valve.null_leakage_PB", 5.86e-4},
      {"valve.null_leakage_AT", 1.15e-3},
      {"valve.null_leakage_BT", 1.15e-3},
      // Hoses: 3.2 m of 19 mm hose (hydroid's default 3 m), 7e8 Pa, 2 bar at 100 l/min.
      {"hose_A.volume", 9.0e-4},
      {"hose_A.bulk_modulus", 7.0e8},
      {"hose_A.flow_coefficient", 3.727e-6},
      {"hose_B.volume", 9.0e-4},
      {"hose_B.bulk_modulus", 7.0e8},
      {"hose_B.flow_coefficient", 3.727e-6},
      {"supply.flow_coefficient", 1.667e-6},  // 10 bar at 100 l/min
      // Cylinder (bore 100 mm, rod 60 mm); dead volumes 0.55 L and oil at 1.5 GPa on this rig's
      // data sheet (hydroid's defaults 0.5 L, 1.4 GPa).
      {"cylinder.area_A", 7.854e-3},
      {"cylinder.area_B", 5.027e-3},
      {"cylinder.stroke", 1.0},
      {"cylinder.dead_volume_A", 5.5e-4},
      {"cylinder.dead_volume_B", 5.5e-4},
      {"cylinder.bulk_modulus", 1.5e9},
      {"cylinder.internal_leakage", 1.0e-13},
      {"cylinder.end_stop_stiffness", 1.0e9},
      {"cylinder.end_stop_damping", 3.0e6},
      {"friction.static_force", 8.0e3},
      {"friction.coulomb_force", 6.0e3},
      {"friction.stribeck_velocity", 0.01},
      {"friction.viscous_coefficient", 2.0e4},
      // Mechanism (hydroid's assumed geometry); inertia 3200 kg m^2 on this data sheet (hydroid 3100).
      {"arm.boom_point_x", -2.20},
      {"arm.boom_point_y", 0.55},
      {"arm.arm_point_x", -0.55},
      {"arm.arm_point_y", 0.05},
      {"arm.arm_cg_x", 1.40},
      {"arm.arm_cg_y", 0.0},
      {"arm.arm_mass", 1100.0},
      {"arm.arm_inertia", 3200.0},
      {"arm.cylinder_min_length", 1.75},
      {"controller.proportional_gain", -8.036},
      {"arm.initial_angle", -50.0 * M_PI / 180.0},
  };
}

BoomReference::BoomReference(const std::map<std::string, double>& values, const std::set<std::string>& effects,
                             bool closed_loop)
    : values_(with_values("BoomReference", nominal_values(), values)), closed_loop_(closed_loop) {
  check_effects("BoomReference", effects, supported_effects());
  auto on = [&](const char* e) { return effects.count(e) != 0; };
  auto v = [&](const char* name) { return values_.at(name); };
  wn_ = v("valve.natural_frequency");
  zeta_ = v("valve.damping_ratio");
  delay_ = on("transport_delay") ? v("valve.delay") : 0.0;
  Qn_PA_ = v("valve.nominal_flow_PA");
  Qn_PB_ = v("valve.nominal_flow_PB");
  Qn_AT_ = v("valve.nominal_flow_AT");
  Qn_BT_ = v("valve.nominal_flow_BT");
  const bool leaky = on("valve_null_leakage");
  L_PA_ = leaky ? v("valve.null_leakage_PA") : 0.0;
  L_PB_ = leaky ? v("valve.null_leakage_PB") : 0.0;
  L_AT_ = leaky ? v("valve.null_leakage_AT") : 0.0;
  L_BT_ = leaky ? v("valve.null_leakage_BT") : 0.0;
  B_ = v("cylinder.bulk_modulus");
  V_hA_ = v("hose_A.volume");
  V_hB_ = v("hose_B.volume");
  B_hA_ = on("hose_compliance") ? v("hose_A.bulk_modulus") : B_;
  B_hB_ = on("hose_compliance") ? v("hose_B.bulk_modulus") : B_;
  hose_losses_ = on("pressure_losses");
  supply_losses_ = on("supply_pressure_drop");
  K_hA_ = v("hose_A.flow_coefficient");
  K_hB_ = v("hose_B.flow_coefficient");
  K_s_ = v("supply.flow_coefficient");
  A_A_ = v("cylinder.area_A");
  A_B_ = v("cylinder.area_B");
  stroke_ = v("cylinder.stroke");
  V_0A_ = v("cylinder.dead_volume_A");
  V_0B_ = v("cylinder.dead_volume_B");
  C_L_ = on("internal_leakage") ? v("cylinder.internal_leakage") : 0.0;
  k_es_ = v("cylinder.end_stop_stiffness");
  c_es_ = v("cylinder.end_stop_damping");
  F_c_ = on("coulomb_friction") ? v("friction.coulomb_force") : 0.0;
  F_s_ = on("stribeck_friction") ? v("friction.static_force") : F_c_;
  v_s_ = v("friction.stribeck_velocity");
  b_ = on("viscous_friction") ? v("friction.viscous_coefficient") : 0.0;
  a_x_ = v("arm.boom_point_x");
  a_y_ = v("arm.boom_point_y");
  b_x_ = v("arm.arm_point_x");
  b_y_ = v("arm.arm_point_y");
  c_x_ = v("arm.arm_cg_x");
  c_y_ = v("arm.arm_cg_y");
  m_ = v("arm.arm_mass");
  I_ = v("arm.arm_inertia");
  L_0_ = v("arm.cylinder_min_length");
  K_p_ = v("controller.proportional_gain");
  theta_0_ = v("arm.initial_angle");
  // The report's relative-opening tables (M-script lookupopenPA/PB/AT/BT over lookupspool...), as
  // repaired from the garbled extraction (the 8th values: 1 for the rising PA and BT tables, the
  // leakage floors for PB and AT; PB's stray "5.86e-5" read as 5.86e-4). Normalised by their
  // maxima; the floor is replaced by the null-leakage parameter (see shape below).
  PA_ = LinearLookupTable({-1.0, -0.5, 0.0, 0.2, 0.4, 0.5, 0.8, 1.0},
                          {5.86e-4, 5.86e-4, 5.86e-4, 0.0329, 0.1003, 0.1600, 0.6635, 1.0});
  PB_ = LinearLookupTable({-1.0, -0.7, -0.5, -0.4, -0.2, 0.0, 0.5, 1.0},
                          {1.0, 0.4951, 0.1599, 0.0997, 0.0324, 5.86e-4, 5.86e-4, 5.86e-4});
  AT_ = LinearLookupTable({-1.0, -0.7, -0.5, -0.4, -0.2, 0.0, 0.5, 1.0},
                          {1.0, 0.5189, 0.1990, 0.1118, 0.0343, 0.00115, 0.00115, 0.00115});
  BT_ = LinearLookupTable({-1.0, -0.5, 0.0, 0.2, 0.4, 0.5, 0.8, 1.0},
                          {0.00115, 0.00115, 0.00115, 0.0347, 0.1102, 0.2088, 0.6821, 1.0});
}

void BoomReference::set_supply(double p_S, double p_T) {
  p_S_ = p_S;
  p_T_ = p_T;
}

std::vector<double> BoomReference::state_scales() const {
  return {1.0, 40.0, 1e7, 1e7, 1e7, 1e7, 1e7, 1.0, 1.0};
}

std::vector<std::string> BoomReference::output_names() const {
  return {"y", "v", "pA", "pB", "theta", "omega", "x", "F", "qA", "qB", "qS", "qT", "pP", "pHA", "pHB", "u"};
}

double BoomReference::max_step() const {
  // The closed loop's delayed controller output reads the angle history: steps below the delay.
  return closed_loop_ && delay_ > 0.0 ? 0.5 * delay_ : 1e-3;
}

std::array<double, 2> BoomReference::cylinder_length(double theta) const {
  // Rod pin r_B = R(theta) b, base pin a fixed: L = |r_B - a|, dL/dtheta = (r_B - a) . dr_B/dtheta / L.
  const double c = std::cos(theta), s = std::sin(theta);
  const double dx = b_x_ * c - b_y_ * s - a_x_, dy = b_x_ * s + b_y_ * c - a_y_;
  const double L = std::hypot(dx, dy);
  const double drx = -b_x_ * s - b_y_ * c, dry = b_x_ * c - b_y_ * s;
  return {L, (dx * drx + dy * dry) / L};
}

double BoomReference::gravity_torque(double theta) const {
  // Potential m g y_G, y_G = c_x sin(theta) + c_y cos(theta): torque -dV/dtheta.
  return -m_ * kGravity * (c_x_ * std::cos(theta) - c_y_ * std::sin(theta));
}

std::array<double, 4> BoomReference::valve_flows(double x, double p_P, double p_T, double p_A, double p_B) const {
  // Opening o = L + (1 - L) shape, shape = (table - floor) / (1 - floor) in [0, 1] (report: tables
  // normalised by their maxima, the floor being the leakage).
  auto opening = [x](const LinearLookupTable& table, double leakage) {
    const double floor = table.min_value(), top = table.max_value();
    return leakage + (1.0 - leakage) * (table(x) - floor) / (top - floor);
  };
  const double k = 1.0 / std::sqrt(kNominalPressureDrop);
  const double Q_PA = Qn_PA_ * opening(PA_, L_PA_) * k * turbulent_root(p_P - p_A, kValveCore);
  const double Q_PB = Qn_PB_ * opening(PB_, L_PB_) * k * turbulent_root(p_P - p_B, kValveCore);
  const double Q_AT = Qn_AT_ * opening(AT_, L_AT_) * k * turbulent_root(p_A - p_T, kValveCore);
  const double Q_BT = Qn_BT_ * opening(BT_, L_BT_) * k * turbulent_root(p_B - p_T, kValveCore);
  return {Q_PA - Q_AT, Q_PB - Q_BT, Q_PA + Q_PB, Q_AT + Q_BT};
}

double BoomReference::line_flow(double K, bool turbulent, double dp) const {
  return turbulent ? K * turbulent_root(dp, kLineCore) : kShortLineConductance * dp;
}

struct BoomReference::Flows {
  double y, v, q_vA, q_vB, q_P, q_T, q_s, q_hA, q_hB, q_L, F_h, F_rod, dL;
};

BoomReference::Flows BoomReference::evaluate(const double* s) const {
  Flows f{};
  const auto [L, dL] = cylinder_length(s[kTheta]);
  f.dL = dL;
  f.y = L - L_0_;
  f.v = dL * s[kOmega];
  const auto q = valve_flows(s[kX], s[kPP], p_T_, s[kPHA], s[kPHB]);
  f.q_vA = q[0];
  f.q_vB = q[1];
  f.q_P = q[2];
  f.q_T = q[3];
  f.q_s = line_flow(K_s_, supply_losses_, p_S_ - s[kPP]);
  f.q_hA = line_flow(K_hA_, hose_losses_, s[kPHA] - s[kPA]);
  f.q_hB = line_flow(K_hB_, hose_losses_, s[kPHB] - s[kPB]);
  f.q_L = C_L_ * (s[kPA] - s[kPB]);
  f.F_h = s[kPA] * A_A_ - s[kPB] * A_B_;
  const double stribeck = F_c_ + (F_s_ - F_c_) * std::exp(-(f.v / v_s_) * (f.v / v_s_));
  const double friction = stribeck * friction_sign(f.v, kFrictionWidth) + b_ * f.v;
  double stop = 0.0;  // one-sided penalty, damping only in contact
  if (f.y < 0.0) stop = -k_es_ * f.y - c_es_ * f.v;
  if (f.y > stroke_) stop = -k_es_ * (f.y - stroke_) - c_es_ * f.v;
  f.F_rod = f.F_h - friction + stop;
  return f;
}

double BoomReference::command_now(const double* s) const {
  const double u = closed_loop_ ? K_p_ * (held_command(0.0) - s[kTheta]) : held_command(0.0);
  return std::clamp(u, -1.0, 1.0);
}

double BoomReference::history_angle(double t) const {
  // Cubic Hermite through the accepted steps' (theta, omega = dtheta/dt); the rest state before t0.
  if (history_.empty() || t <= history_.front()[0]) return history_.empty() ? theta_0_ : history_.front()[1];
  if (t >= history_.back()[0]) return history_.back()[1] + history_.back()[2] * (t - history_.back()[0]);
  const auto hi = std::upper_bound(history_.begin(), history_.end(), t,
                                   [](double value, const std::array<double, 3>& h) { return value < h[0]; });
  const auto& b = *hi;
  const auto& a = *(hi - 1);
  const double h = b[0] - a[0], r = (t - a[0]) / h;
  const double h00 = (1 + 2 * r) * (1 - r) * (1 - r), h10 = r * (1 - r) * (1 - r), h01 = r * r * (3 - 2 * r),
               h11 = r * r * (r - 1);
  return h00 * a[1] + h10 * h * a[2] + h01 * b[1] + h11 * h * b[2];
}

double BoomReference::delayed_command(double t, const double* s) const {
  if (!closed_loop_) return std::clamp(held_command(delay_), -1.0, 1.0);
  if (delay_ <= 0.0) return command_now(s);
  return std::clamp(K_p_ * (held_command(delay_) - history_angle(t - delay_)), -1.0, 1.0);
}

void BoomReference::accepted_step(double t, const double* y) {
  if (!closed_loop_ || delay_ <= 0.0) return;
  history_.push_back({t, y[kTheta], y[kOmega]});
  while (history_.size() > 2 && history_[1][0] < t - 2.0 * delay_) history_.pop_front();
}

void BoomReference::evaluate_into(double t, const double* s, double* ds, double* out) const {
  const Flows f = evaluate(s);
  if (ds != nullptr) {
    const double u = delayed_command(t, s);
    ds[kX] = s[kXDot];
    ds[kXDot] = wn_ * wn_ * (u - s[kX]) - 2.0 * zeta_ * wn_ * s[kXDot];  // report Fig. 2: 2nd-order lag
    ds[kPP] = B_ / kSupplyLineVolume * (f.q_s - f.q_P);
    ds[kPHA] = B_hA_ / V_hA_ * (f.q_vA - f.q_hA);
    ds[kPHB] = B_hB_ / V_hB_ * (f.q_vB - f.q_hB);
    ds[kPA] = B_ / (V_0A_ + A_A_ * f.y) * (f.q_hA - A_A_ * f.v - f.q_L);
    ds[kPB] = B_ / (V_0B_ + A_B_ * (stroke_ - f.y)) * (f.q_hB + A_B_ * f.v + f.q_L);
    ds[kTheta] = s[kOmega];
    ds[kOmega] = (f.F_rod * f.dL + gravity_torque(s[kTheta])) / I_;  // virtual work: torque = F dL/dtheta
  }
  if (out != nullptr) {
    const double values[] = {f.y,    f.v,    s[kPA], s[kPB], s[kTheta], s[kOmega], s[kX],   f.F_h,
                             f.q_vA, f.q_vB, f.q_s,  f.q_T,  s[kPP],    s[kPHA],   s[kPHB], command_now(s)};
    std::copy(std::begin(values), std::end(values), out);
  }
}

void BoomReference::derivatives(double t, const double* s, double* ds) const { evaluate_into(t, s, ds, nullptr); }

void BoomReference::outputs(double t, const double* s, double* out) const { evaluate_into(t, s, nullptr, out); }

void BoomReference::derivatives_and_outputs(double t, const double* s, double* ds, double* out) const {
  evaluate_into(t, s, ds, out);
}

std::vector<double> BoomReference::rest_state() const {
  // Unknowns z (scaled): pP, pHA, pHB, pA, pB [MPa] and omega [mrad/s] (open loop) or theta [10 mrad]
  // (closed loop); residuals: the flows that make the pressures move [1e-4 m^3/s] and the joint's
  // torque [1e4 N m].
  const double p_bridge = p_T_ + 0.2 * (p_S_ - p_T_);
  const double theta_ref = held_command(0.0);
  auto state_of = [&](const Eigen::Matrix<double, 6, 1>& z) {
    std::vector<double> s(kStates, 0.0);
    s[kPP] = 1e6 * z[0];
    s[kPHA] = 1e6 * z[1];
    s[kPHB] = 1e6 * z[2];
    s[kPA] = 1e6 * z[3];
    s[kPB] = 1e6 * z[4];
    s[kTheta] = closed_loop_ ? theta_ref + 1e-2 * z[5] : theta_0_;
    s[kOmega] = closed_loop_ ? 0.0 : 1e-3 * z[5];
    s[kX] = command_now(s.data());
    return s;
  };
  auto residual = [&](const Eigen::Matrix<double, 6, 1>& z) {
    const std::vector<double> s = state_of(z);
    const Flows f = evaluate(s.data());
    Eigen::Matrix<double, 6, 1> r;
    r[0] = (f.q_s - f.q_P) / 1e-4;
    r[1] = (f.q_vA - f.q_hA) / 1e-4;
    r[2] = (f.q_vB - f.q_hB) / 1e-4;
    r[3] = (f.q_hA - A_A_ * f.v - f.q_L) / 1e-4;
    r[4] = (f.q_hB + A_B_ * f.v + f.q_L) / 1e-4;
    r[5] = (f.F_rod * f.dL + gravity_torque(s[kTheta])) / 1e4;
    return r;
  };
  Eigen::Matrix<double, 6, 1> z;
  z << p_S_ / 1e6, p_bridge / 1e6, p_bridge / 1e6, p_bridge / 1e6, p_bridge / 1e6, 0.0;
  Eigen::Matrix<double, 6, 1> r = residual(z);
  for (int it = 0; it < 200 && r.norm() > 1e-12; ++it) {
    Eigen::Matrix<double, 6, 6> J;
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> zp = z, zm = z;
      const double h = 1e-6;
      zp[j] += h;
      zm[j] -= h;
      J.col(j) = (residual(zp) - residual(zm)) / (2.0 * h);
    }
    Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 6, 6>> cod(J);
    cod.setThreshold(1e-10);
    const Eigen::Matrix<double, 6, 1> dz = -cod.solve(r);  // minimum norm: leaves a free direction alone
    double lambda = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 40 && !improved; ++ls, lambda *= 0.5) {
      const Eigen::Matrix<double, 6, 1> trial = z + lambda * dz;
      const Eigen::Matrix<double, 6, 1> rt = residual(trial);
      if (rt.allFinite() && rt.norm() < (1.0 - 1e-4 * lambda) * r.norm()) {
        z = trial;
        r = rt;
        improved = true;
      }
    }
    if (!improved) break;
  }
  if (!(r.norm() < 1e-8)) throw std::runtime_error("BoomReference: no rest state (residual " + std::to_string(r.norm()) + ")");
  return state_of(z);
}

}  // namespace hydroid::reference
