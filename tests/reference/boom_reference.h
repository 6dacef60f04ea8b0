#pragma once
// Reference simulator of the excavator-arm circuit (report: 000_..., Fig. 1), written from the
// report independently of hydroid's `boom` system (models/systems/boom.h), to make test data that
// hydroid did not make. Where it differs from hydroid on purpose:
//   * lines with their own nodes, in the form the report draws (Fig. 11-12: "one volume and one
//     orifice block acts as a hose"): valve port --> hose volume (pressure pHA) --> hose orifice -->
//     chamber A; likewise B. The supply line: measured pS --> line orifice --> line volume
//     (pressure pP, 1 L of oil) --> valve port P. hydroid lumps each hose's volume with its chamber
//     and puts the resistance at the valve end; its supply line has no volume.
//   * relative openings interpolated LINEARLY between the table points (Simulink 1-D Lookup Table
//     default); hydroid: a monotone cubic through the same points.
//   * g = 9.81 m/s^2 (hydroid: 9.80665); its own regularisations (regularisation.h): orifices with a
//     cubic laminar core of half-width 0.2 bar (valve) and 0.1 bar (lines), friction sign tanh(v / 0.5
//     mm/s); command and controller saturations are exact clamps; end stops are one-sided penalty
//     springs with damping in contact only.
//   * the transport delay is exact in both modes (closed loop: the controller's output delayed
//     through a history of the joint angle); hydroid uses a Pade approximant in closed loop.
//   * mechanism written from the law of cosines / virtual work: torque = F dL/dtheta, gravity from
//     the potential m g y_G(theta).
// Same laws as hydroid (from the report): 2nd-order valve dynamics on the saturated command, the
// orifice flow Q = Qn o sqrt(dp / 0.5 MPa), the null leakage as the openings' floor
// o = L + (1 - L) shape(x), the Stribeck map (Fs - Fc) exp(-(v/vs)^2), the P controller
// u = Kp (theta_ref - theta).
//
// States: x, x_dot (spool), pP (supply line), pHA, pHB (hose volumes), pA, pB (chambers), theta,
// omega. Outputs: y (piston from the retracted stop), v, pA, pB, theta, omega, x, F (pA A_A - pB
// A_B), qA, qB (valve port flows into the hoses), qS (drawn from pS), qT (returned to the tank), pP,
// pHA, pHB, u (the valve command before the delay).
//
// Effects (hydroid's names and parameters; off = as hydroid's baseline without the effect):
//   transport_delay       valve.delay                                         off: D = 0
//   valve_null_leakage    valve.null_leakage_PA/PB/AT/BT                      off: L = 0 (tight)
//   coulomb_friction      friction.coulomb_force                              off: Fc = 0
//   stribeck_friction     friction.static_force, friction.stribeck_velocity   off: Fs = Fc
//   viscous_friction      friction.viscous_coefficient                        off: b = 0
//   hose_compliance       hose_A/B.bulk_modulus (hose volumes' modulus)       off: the oil's modulus
//   pressure_losses       hose_A/B.flow_coefficient (hose orifices)           off: a short laminar line
//   internal_leakage      cylinder.internal_leakage                           off: 0
//   supply_pressure_drop  supply.flow_coefficient (supply line orifice)       off: a short laminar line
// A line without its effect keeps its node, behind a laminar conductance of 2e-7 m^3/(s Pa): 0.08 bar
// at 100 l/min, 0.006 bar at the ~7 l/min of the standard commands (noise: 0.05 bar). (A lossless
// line cannot have its own node; this conductance sets the stiffest mode, ~5e5 1/s, and so the
// explicit integrator's step, ~6 us.)
//
// Rest state (rest_state): open loop, theta = arm.initial_angle, the spool at the first command, and
// pressures and joint rate with every other derivative 0 (a leaky valve lets the arm creep);
// closed loop, omega = 0 and theta where the controller holds the load. Newton on the derivative
// residuals with minimum-norm steps from the pressures pS (line) and pT + (pS - pT)/5 (hoses,
// chambers): where the equilibrium is not unique (a tight valve traps the chambers' oil) that picks
// the point of the equilibrium set nearest to the start.

#include <array>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/reference/lookup_table.h"
#include "tests/reference/plant.h"

namespace hydroid::reference {

class BoomReference : public Plant {
 public:
  enum State { kX, kXDot, kPP, kPHA, kPHB, kPA, kPB, kTheta, kOmega, kStates };

  static constexpr double kGravity = 9.81;               ///< [m/s^2]
  static constexpr double kSupplyLineVolume = 1.0e-3;    ///< [m^3] oil in the supply line (1 L)
  static constexpr double kShortLineConductance = 2e-7;  ///< [m^3/(s Pa)] a line without its loss effect
  static constexpr double kValveCore = 2.0e4;            ///< [Pa] laminar core of the valve orifices
  static constexpr double kLineCore = 1.0e4;             ///< [Pa] laminar core of the line orifices
  static constexpr double kFrictionWidth = 5.0e-4;       ///< [m/s] tanh width of the friction sign
  static constexpr double kNominalPressureDrop = 5.0e5;  ///< [Pa] of the nominal flows (report: 0.5 MPa)

  /// The effects this rig can hide (hydroid's names).
  static const std::vector<std::string>& supported_effects();
  /// Every parameter by hydroid's name with the rig's nominal value (its data sheet): the values
  /// hydroid's boom takes by default, except where noted in the implementation.
  static std::map<std::string, double> nominal_values();

  /// `values` override nominal_values() by name (unknown names throw std::invalid_argument);
  /// `effects` switched on (names of supported_effects()).
  BoomReference(const std::map<std::string, double>& values, const std::set<std::string>& effects,
                bool closed_loop);

  /// Supply and tank pressures of the recordings [Pa] (measured and constant; default 200 and 2 bar).
  void set_supply(double p_S, double p_T);

  std::size_t state_size() const override { return kStates; }
  std::vector<double> state_scales() const override;
  std::vector<std::string> output_names() const override;
  std::string command_name() const override { return closed_loop_ ? "theta_ref" : "u"; }
  void derivatives(double t, const double* y, double* dydt) const override;
  void outputs(double t, const double* y, double* out) const override;
  void derivatives_and_outputs(double t, const double* y, double* dydt, double* out) const override;
  std::vector<double> rest_state() const override;
  double command_delay() const override { return delay_; }
  double max_step() const override;
  void accepted_step(double t, const double* y) override;

  /// Valve port flows at spool x and port pressures (P, T, A, B) [Pa]: {q_A, q_B, q_P, q_T}.
  std::array<double, 4> valve_flows(double x, double p_P, double p_T, double p_A, double p_B) const;
  /// Cylinder length L(theta) [m] and dL/dtheta [m/rad].
  std::array<double, 2> cylinder_length(double theta) const;
  /// Gravity torque about the joint [N m].
  double gravity_torque(double theta) const;
  double supply_pressure() const { return p_S_; }
  double tank_pressure() const { return p_T_; }

 private:
  struct Flows;
  Flows evaluate(const double* y) const;
  /// State derivative and/or outputs (null: not wanted) from one evaluation.
  void evaluate_into(double t, const double* y, double* dydt, double* out) const;
  double line_flow(double K, bool turbulent, double dp) const;
  double command_now(const double* y) const;
  double delayed_command(double t, const double* y) const;
  double history_angle(double t) const;

  std::map<std::string, double> values_;
  bool closed_loop_;
  // Effective coefficients (effects applied).
  double wn_, zeta_, delay_;
  double Qn_PA_, Qn_PB_, Qn_AT_, Qn_BT_, L_PA_, L_PB_, L_AT_, L_BT_;
  double V_hA_, V_hB_, B_hA_, B_hB_, K_hA_, K_hB_, K_s_;
  bool hose_losses_, supply_losses_;
  double A_A_, A_B_, stroke_, V_0A_, V_0B_, B_, C_L_, k_es_, c_es_;
  double F_s_, F_c_, v_s_, b_;
  double a_x_, a_y_, b_x_, b_y_, c_x_, c_y_, m_, I_, L_0_;
  double K_p_, theta_0_;
  double p_S_ = 2.0e7, p_T_ = 2.0e5;
  LinearLookupTable PA_, PB_, AT_, BT_;
  std::deque<std::array<double, 3>> history_;  ///< (t, theta, omega) of accepted steps (closed loop + delay)
};

}  // namespace hydroid::reference
