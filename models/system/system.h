#pragma once
// The system concept: how a hydraulic system (boom, actuator, shaking table, or a toy in a test)
// is written so that the same code simulates with double, fits with ceres::Jet, and is found by
// name by `hydroid simulate` / `hydroid generate`.
//
// A system is a class S with
//
//   static const SystemDeclaration& declaration();          // states, inputs, outputs, parameters,
//                                                           // effects, modes -- all by name
//   S(const EffectSet& effects);                            // effects fixed at construction
//   S(const EffectSet& effects, const std::string& mode);   // optional: systems with modes ("" = default)
//   S(const EffectSet& effects, const std::string& mode, const StructureChoices& structure);
//                                                           // optional: systems with structure options
//                                                           // (declaration().structure; absent = default)
//
//   template <typename T>
//   void derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs, T* state_dot) const;
//   template <typename T>
//   void outputs(T t, const T* state, const T* params, const InputSource<T>& inputs, T* out) const;
//   template <typename T>
//   void initial_state(T t0, const T* params, const InputSource<T>& inputs, T* state) const;
//
// Optional, for speed: both at one state from one shared evaluation (equal to calling the two):
//   template <typename T>
//   void outputs_and_derivatives(T t, const T* state, const T* params, const InputSource<T>& inputs,
//                                T* out, T* state_dot) const;
// simulate_rk4 then computes each sample's outputs together with the next step's first stage (one
// evaluation fewer per sample: 4 instead of 5 at one step per sample).
//
// Conventions:
//   - `state`, `state_dot` have declaration().states.size() entries, in declaration order; `params`
//     has declaration().parameters.size() entries in declaration order ALWAYS, whatever the effects
//     (the parameters of an effect that is off are simply not read; fits hold them fixed);
//     `out` has declaration().outputs.size() entries; inputs(i, t) reads declared input i.
//   - Members are const and pure: no I/O, no hidden state, no caching between calls. They must work
//     for T = double and T = ceres::Jet<double, N> (STYLE §8: `using std::sqrt;`, T(k) constants,
//     no branching on parameter values; branching on the EffectSet or the mode is fine, it is fixed).
//   - initial_state writes a consistent start (static equilibrium at the inputs at t0: e.g. chamber
//     pressures that balance the load with the valve at null), so a simulation starts without a
//     start-up transient. A system whose equilibrium has no closed form may solve for it with a few
//     Newton steps on T (the derivative then flows through the solve).
//   - Look up indices once (constructor or static constants) with declaration().parameter_index(),
//     never hand-written numbers scattered in the physics; a test checks the declaration is
//     consistent: EXPECT_EQ(S::declaration().Validate(), "").
//   - Parameter names are "component.parameter"; input/output names are the data contract's.
//
// check_system<S>() static_asserts the members exist with the right signatures for double.
//
// Tiny example (a mass-spring-damper driven by a force input, the shape every system follows):
//
//   class Oscillator {
//    public:
//     static const SystemDeclaration& declaration() {
//       static const SystemDeclaration d = [] {
//         SystemDeclaration d;
//         d.name = "oscillator";
//         d.description = "mass on a spring and damper, force input";
//         d.states = {{"x", "m", 1e-2, "position"}, {"v", "m/s", 1e-1, "velocity"}};
//         d.inputs = {{"F", "N", "applied force"}};
//         d.outputs = {{"x", "m", "position"}, {"v", "m/s", "velocity"}};
//         d.parameters = {
//             {"load.mass", "m", "kg", 10.0, 0.1, 1e4, 10.0, "assumed", "moving mass"},
//             {"load.stiffness", "k", "N/m", 1e4, 0.0, 1e9, 1e4, "assumed", "spring rate"},
//             {"load.damping", "c", "N s/m", 50.0, 0.0, 1e6, 50.0, "assumed", "viscous damping"},
//             {"input.delay", "D", "s", 0.0, 0.0, 0.1, 1e-3, "assumed", "force transport delay"}};
//         d.effects = {{Effect::transport_delay, {"input.delay"}, "F(t - D)"}};
//         return d;
//       }();
//       return d;
//     }
//     explicit Oscillator(const EffectSet& effects) : delayed_(effects.has(Effect::transport_delay)) {}
//
//     template <typename T>
//     void derivatives(T t, const T* x, const T* p, const InputSource<T>& in, T* xdot) const {
//       const T force = in(0, delayed_ ? T(t - p[3]) : t);
//       xdot[0] = x[1];
//       xdot[1] = (force - p[1] * x[0] - p[2] * x[1]) / p[0];
//     }
//     template <typename T>
//     void outputs(T, const T* x, const T*, const InputSource<T>&, T* y) const { y[0] = x[0]; y[1] = x[1]; }
//     template <typename T>
//     void initial_state(T t0, const T* p, const InputSource<T>& in, T* x) const {
//       x[0] = in(0, t0) / p[1];   // static deflection under the initial force
//       x[1] = T(0.0);
//     }
//    private:
//     bool delayed_;
//   };
//
// Simulating it (models/system/rk4.h):
//
//   InputTable table{{"F"}, time, {force}};  table.Finalize();
//   Oscillator sys(EffectSet{});
//   Trajectory<double> out;
//   SimulationStatus status = simulate_rk4(sys, params.data(), InputSource<double>(table), time, {}, &out);
//
// In a fit (output error over a whole record), a Ceres functor holds the system, the InputTable
// (input_table_from in ident/simulation/simulate_experiment.h builds it from an Experiment) and a
// FIXED max_step, and calls simulate_rk4 with T = Jet:
//   - choose the step once, before the fit, with choose_rk4_step at the start values (and perhaps
//     at the bounds' corners); a step that changed with the parameters would make the cost jump;
//   - when the status is not ok (parameters the solver tried make the system unstable or too
//     stiff for the step) return false from the functor: Ceres rejects the step and shrinks its
//     trust region, no NaN enters the solver;
//   - the InputSource is a view: the InputTable must outlive every simulation that reads it.
//
// The reference integrator (Rosenbrock, Jacobian by Jet through the same derivatives()) and the
// automatic step choice are in ident/simulation/; the name registry for the command line is
// ident/simulation/system_registry.h.

#include <string>
#include <type_traits>
#include <utility>

#include "models/system/declaration.h"
#include "models/system/input_source.h"

namespace hydroid {

/// Compile-time check of the concept for double (put `static_assert(check_system<S>());` under a
/// system's definition or in its test).
template <typename S>
constexpr bool check_system();

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

namespace system_detail {
template <typename S, typename = void>
struct has_members : std::false_type {};
template <typename S>
struct has_members<
    S, std::void_t<decltype(S::declaration()),
                   decltype(std::declval<const S&>().derivatives(0.0, std::declval<const double*>(),
                                                                 std::declval<const double*>(),
                                                                 std::declval<const InputSource<double>&>(),
                                                                 std::declval<double*>())),
                   decltype(std::declval<const S&>().outputs(0.0, std::declval<const double*>(),
                                                             std::declval<const double*>(),
                                                             std::declval<const InputSource<double>&>(),
                                                             std::declval<double*>())),
                   decltype(std::declval<const S&>().initial_state(0.0, std::declval<const double*>(),
                                                                   std::declval<const InputSource<double>&>(),
                                                                   std::declval<double*>()))>>
    : std::true_type {};

/// Whether S has the optional outputs_and_derivatives() for scalar T.
template <typename S, typename T, typename = void>
struct has_outputs_and_derivatives : std::false_type {};
template <typename S, typename T>
struct has_outputs_and_derivatives<
    S, T,
    std::void_t<decltype(std::declval<const S&>().outputs_and_derivatives(
        std::declval<T>(), std::declval<const T*>(), std::declval<const T*>(), std::declval<const InputSource<T>&>(),
        std::declval<T*>(), std::declval<T*>()))>> : std::true_type {};
}  // namespace system_detail

template <typename S>
constexpr bool check_system() {
  static_assert(std::is_same_v<decltype(S::declaration()), const SystemDeclaration&>,
                "a system needs: static const SystemDeclaration& declaration();");
  static_assert(std::is_constructible_v<S, const EffectSet&> ||
                    std::is_constructible_v<S, const EffectSet&, const std::string&>,
                "a system is constructed from (const EffectSet&) or (const EffectSet&, const std::string& mode)");
  static_assert(system_detail::has_members<S>::value,
                "a system needs const templated derivatives(t, state, params, inputs, state_dot), "
                "outputs(t, state, params, inputs, out) and initial_state(t0, params, inputs, state)");
  return true;
}

/// Constructs S from effects, mode and structure choices, whichever constructor it has (mode must be
/// "" or "default" for a system without a mode constructor, `structure` empty for one without a
/// structure constructor; the caller checks both against the declaration, whose `structure` lists
/// what the system's constructor reads).
template <typename S>
S make_system(const EffectSet& effects, const std::string& mode, const StructureChoices& structure = {}) {
  if constexpr (std::is_constructible_v<S, const EffectSet&, const std::string&, const StructureChoices&>) {
    return S(effects, mode, structure);
  } else if constexpr (std::is_constructible_v<S, const EffectSet&, const std::string&>) {
    (void)structure;
    return S(effects, mode);
  } else {
    (void)structure;
    return S(effects);
  }
}

}  // namespace hydroid
