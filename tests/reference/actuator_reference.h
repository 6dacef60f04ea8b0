#pragma once
// Reference simulator of one shaking-table actuator (Plummer 2008: 001_...), written from the paper
// independently of hydroid's `actuator` system (models/systems/actuator.h). Where it differs from
// hydroid on purpose:
//   * a pushrod with mass between piston and table (Fig. 8 draws the pushrod Kp, Cp; here its 40 kg
//     sit between two half-springs 2 Kp, 2 Cp). Off the mount_compliance effect the pushrod is stiff
//     (2e10 N/m, 4e5 N s/m), not rigid: hydroid's baseline moves piston and table as one mass.
//   * the spool saturates at its end stops hard-ish: x_dot = v_s gated linearly over the last 0.002
//     of stroke towards a stop (hydroid: a C^1 cubic gate over 0.02); the slew limit is an exact
//     clamp of the lag state (hydroid: a smooth saturation with 1 % corners).
//   * overlap as a dead band with rounded edges: xv = 0 for |x| <= L/4, (|x| - L/4)^2 / L for
//     L/4 < |x| < 3L/4, |x| - L/2 beyond (same asymptote x - L/2 as hydroid's reading of eqs. 7-9,
//     which is quadratic over the whole band |x| <= L).
//   * null leakage as a land opening in quadrature, sqrt(xv+^2 + xn^2) (hydroid: xv+ + xn).
//   * manifold and valve-body losses (eqs. 14-15) solved exactly at each port's junction (a 1-D
//     root per port: valve flow = loss flow), also when both lands conduct; hydroid: each path in
//     series with its own copy of the loss (exact when one land per port is open).
//   * supply: accumulator (eqs. 20-22) filled by the pump Qp, its surplus dumped by a relief valve
//     of gain 1e-6 m^3/(s Pa) above Ps (a relief override of 0.014 bar at rest); hydroid: the gas
//     volume gated at its full value.
//   * its own regularisations (regularisation.h): orifices with a cubic laminar core of half-width
//     0.5 bar (hydroid 1 bar, another form), friction sign tanh(v / 0.5 mm/s) (hydroid 1 mm/s),
//     hard floors for the chamber volumes and the cavitation pressure (the pressure states run on
//     below it as a cavity's volume, as hydroid's; the outputs are the physical pressures).
// Same laws as hydroid (from the paper): eqs. (1)-(6) for the chambers, leakage and bleed, the
// valve dynamics of eq. (16)-(17) / Fig. 7 with the delay exact on the held command, eqs.
// (25)-(27) for mount and piston, Coulomb and viscous friction on the piston.
//
// States: x, v (spool lag), p1, p2, ym, ym_dot, ya, ya_dot, yr, yr_dot (pushrod), yt, yt_dot, va.
// Outputs: y (= ya - ym, LVDT), v, a (piston acceleration), pA (p1), pB (p2), F (pushrod force at the
// table joint, compression > 0), x, qA (into side 1), qB (out of side 2), pS (supply at the valve).
//
// Effects (hydroid's names and parameters; off = as hydroid's baseline without the effect):
//   transport_delay (valve.delay), slew_rate_limit (valve.slew_rate_limit), valve_overlap
//   (valve.overlap), valve_null_leakage (valve.null_opening), pressure_losses
//   (valve.body_coefficient, manifold.flow_coefficient), internal_leakage
//   (cylinder.leakage_coefficient), cross_port_bleed (cylinder.bleed_coefficient), coulomb_friction
//   (friction.coulomb_force), viscous_friction (friction.viscous_coefficient), mount_compliance
//   (mount.stiffness, mount.damping, mount.body_mass, pushrod.stiffness, pushrod.damping; off: rigid
//   mount, stiff pushrod), supply_pressure_drop (accumulator.volume, accumulator.precharge_pressure,
//   accumulator.polytropic_index, pump.flow; off: pa = supply.pressure).
//
// Rest state: the command must start at 0; spool at 0, everything at rest, p1 = p2 = (pa + Pr)/2 (the
// symmetric valve's bridge), pa at the relief's override of Ps (supply effect) or Ps.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/reference/plant.h"

namespace hydroid::reference {

class ActuatorReference : public Plant {
 public:
  enum State { kX, kLag, kP1, kP2, kYm, kYmDot, kYa, kYaDot, kYr, kYrDot, kYt, kYtDot, kVa, kStates };

  static constexpr double kPushrodMass = 40.0;              ///< [kg]
  static constexpr double kStiffPushrodStiffness = 2.0e10;  ///< [N/m] the pushrod off mount_compliance
  static constexpr double kStiffPushrodDamping = 4.0e5;     ///< [N s/m] (ratio 2e-5 s, as the paper's A12)
  static constexpr double kSpoolStopWidth = 0.002;          ///< [-] linear gate before |x| = 1
  static constexpr double kOrificeCore = 5.0e4;             ///< [Pa] laminar core of every orifice
  static constexpr double kFrictionWidth = 5.0e-4;          ///< [m/s] tanh width of the friction sign
  static constexpr double kReliefGain = 1.0e-6;             ///< [m^3/(s Pa)] relief valve above Ps

  static const std::vector<std::string>& supported_effects();
  /// Every parameter by hydroid's name with the rig's nominal value (its data sheet).
  static std::map<std::string, double> nominal_values();

  ActuatorReference(const std::map<std::string, double>& values, const std::set<std::string>& effects);

  std::size_t state_size() const override { return kStates; }
  std::vector<double> state_scales() const override;
  std::vector<std::string> output_names() const override;
  std::string command_name() const override { return "u"; }
  void derivatives(double t, const double* y, double* dydt) const override;
  void outputs(double t, const double* y, double* out) const override;
  void derivatives_and_outputs(double t, const double* y, double* dydt, double* out) const override;
  std::vector<double> rest_state() const override;
  double command_delay() const override { return delay_; }
  double max_step() const override { return 1e-3; }

  /// Effective opening xv(x) of the spool (overlap applied when on).
  double effective_opening(double x) const;

  struct ValveFlows {
    double q1;   ///< into side 1 [m^3/s]
    double q2;   ///< out of side 2 [m^3/s]
    double q_s;  ///< drawn from the supply [m^3/s]
    double pv1;  ///< junction pressure, port 1 [Pa]
    double pv2;  ///< junction pressure, port 2 [Pa]
  };
  /// Valve flows at spool x, supply pa and cylinder pressures p1, p2 (losses solved at the ports).
  ValveFlows valve_flows(double x, double pa, double p1, double p2) const;
  /// Supply pressure at gas volume va (accumulator on) [Pa].
  double accumulator_pressure(double va) const;

 private:
  struct Evaluation;
  Evaluation evaluate(const double* s) const;
  /// State derivative and/or outputs (null: not wanted) from one evaluation.
  void evaluate_into(const double* y, double* dydt, double* out) const;

  std::map<std::string, double> values_;
  double wn_, zeta_, delay_, slew_;
  bool slew_on_, overlap_on_, losses_on_, mount_on_, supply_on_;
  double Kv_, L_, x_n_, K_loss_, Pr_;
  double A_, V_, B_, Cl_, Cb_, v_min_, p_c_;
  double Km_, Cm_, Mc_, Mp_, Kp_, Cp_, Mt_;
  double Ps_, Vs_, n_, Qp_;
  double Fc_, b_;
};

}  // namespace hydroid::reference
