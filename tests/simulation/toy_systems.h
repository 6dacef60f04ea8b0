#pragma once
// Toy systems for the simulation framework's tests. Both follow the concept of
// models/system/system.h exactly like the real systems (boom, actuator, table) do.
//
//   Oscillator: mass-spring-damper, force input F (optionally delayed by input.delay), analytic
//     solutions known. States y [m], v [m/s]; outputs y, v, a (data contract names).
//
//   OilColumn: a stiff chamber + mass. Flow q (input "qA") into a chamber of volume V with
//     bulk modulus B (B/V = 1e12 Pa/m^3) and a leakage orifice K_l to tank; the chamber
//     pressure pushes a piston of area A on a mass-spring. Governing equations:
//         dp/dt = (B/V) (q - A v - K_l p)
//         m dv/dt = A p - k x - c v
//     With B/V = 1e12, K_l = 1e-7 m^3/(s Pa) the pressure relaxes at (B/V) K_l = 1e5 1/s while the
//     mechanics moves at ~10 rad/s: stiffness ratio 1e4.

#include <string>

#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/system.h"

namespace hydroid::testing {

class Oscillator {
 public:
  enum Param { kMass, kStiffness, kDamping, kDelay };

  static const SystemDeclaration& declaration() {
    static const SystemDeclaration d = [] {
      SystemDeclaration d;
      d.name = "oscillator";
      d.description = "mass on a spring and damper, force input (test toy)";
      d.states = {{"y", "m", 1e-2, "position"}, {"v", "m/s", 1e-1, "velocity"}};
      d.inputs = {{"F", "N", "applied force"}};
      d.outputs = {{"y", "m", "position"}, {"v", "m/s", "velocity"}, {"a", "m/s^2", "acceleration"}};
      d.parameters = {
          {"load.mass", "m", "kg", 10.0, 0.1, 1e4, 10.0, "assumed", "moving mass"},
          {"load.stiffness", "k", "N/m", 1e4, 0.0, 1e9, 1e4, "assumed", "spring rate"},
          {"load.damping", "c", "N s/m", 50.0, -1e6, 1e6, 50.0, "assumed", "viscous damping (negative: unstable, for tests)"},
          {"input.delay", "D", "s", 0.0, 0.0, 0.1, 1e-3, "assumed", "force transport delay"}};
      d.effects = {{Effect::transport_delay, {"input.delay"}, "F(t - D)"}};
      return d;
    }();
    return d;
  }

  explicit Oscillator(const EffectSet& effects) : delayed_(effects.has(Effect::transport_delay)) {}

  template <typename T>
  T acceleration(T t, const T* x, const T* p, const InputSource<T>& in) const {
    const T force = in(0, delayed_ ? T(t - p[kDelay]) : t);
    return (force - p[kStiffness] * x[0] - p[kDamping] * x[1]) / p[kMass];
  }
  template <typename T>
  void derivatives(T t, const T* x, const T* p, const InputSource<T>& in, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = acceleration(t, x, p, in);
  }
  template <typename T>
  void outputs(T t, const T* x, const T* p, const InputSource<T>& in, T* y) const {
    y[0] = x[0];
    y[1] = x[1];
    y[2] = acceleration(t, x, p, in);
  }
  template <typename T>
  void initial_state(T t0, const T* p, const InputSource<T>& in, T* x) const {
    x[0] = in(0, delayed_ ? T(t0 - p[kDelay]) : t0) / p[kStiffness];  // static deflection
    x[1] = T(0.0);
  }

 private:
  bool delayed_;
};
static_assert(check_system<Oscillator>());

class OilColumn {
 public:
  enum Param { kStiffnessRatio, kLeakage, kArea, kMass, kSpring, kDamping };

  static const SystemDeclaration& declaration() {
    static const SystemDeclaration d = [] {
      SystemDeclaration d;
      d.name = "oil_column";
      d.description = "stiff oil chamber driving a mass-spring (test toy)";
      d.states = {{"pA", "Pa", 1e6, "chamber pressure"},
                  {"y", "m", 1e-2, "piston position"},
                  {"v", "m/s", 1e-1, "piston velocity"}};
      d.inputs = {{"qA", "m^3/s", "flow into the chamber"}};
      d.outputs = {{"pA", "Pa", "chamber pressure"}, {"y", "m", "position"}, {"v", "m/s", "velocity"}};
      d.parameters = {
          {"chamber.bulk_over_volume", "B/V", "Pa/m^3", 1e12, 1e9, 1e15, 1e12, "assumed", "oil stiffness B/V"},
          {"chamber.leakage", "K_l", "m^3/(s Pa)", 1e-7, 0.0, 1e-5, 1e-7, "assumed", "laminar leakage to tank"},
          {"piston.area", "A", "m^2", 1e-4, 1e-6, 1e-1, 1e-4, "assumed", "piston area"},
          {"load.mass", "m", "kg", 100.0, 0.1, 1e5, 100.0, "assumed", "moving mass"},
          {"load.stiffness", "k", "N/m", 1e4, 0.0, 1e9, 1e4, "assumed", "spring rate"},
          {"load.damping", "c", "N s/m", 20.0, 0.0, 1e6, 20.0, "assumed", "viscous damping"}};
      return d;
    }();
    return d;
  }

  explicit OilColumn(const EffectSet&) {}

  template <typename T>
  void derivatives(T t, const T* x, const T* p, const InputSource<T>& in, T* xdot) const {
    const T q = in(0, t);
    xdot[0] = p[kStiffnessRatio] * (q - p[kArea] * x[2] - p[kLeakage] * x[0]);
    xdot[1] = x[2];
    xdot[2] = (p[kArea] * x[0] - p[kSpring] * x[1] - p[kDamping] * x[2]) / p[kMass];
  }
  template <typename T>
  void outputs(T, const T* x, const T*, const InputSource<T>&, T* y) const {
    y[0] = x[0];
    y[1] = x[1];
    y[2] = x[2];
  }
  template <typename T>
  void initial_state(T t0, const T* p, const InputSource<T>& in, T* x) const {
    // Equilibrium: v = 0, q = K_l p, A p = k x.
    x[0] = in(0, t0) / p[kLeakage];
    x[1] = p[kArea] * x[0] / p[kSpring];
    x[2] = T(0.0);
  }
};
static_assert(check_system<OilColumn>());

}  // namespace hydroid::testing
