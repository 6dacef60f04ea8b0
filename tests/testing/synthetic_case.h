#pragma once
// Synthetic diagnosis cases: an experiment of a system with hidden effect(s) on, made by the
// Rosenbrock reference integrator on a grid 4x finer than the samples with the generator's sensor
// model (ident/generate/sensor.h: seeded white noise), a validation experiment with a different
// input, and a baseline setup without the hidden effect(s). Shared by tests/diagnosis,
// tests/diagnosis_long, tests/system_fit and bench/diagnose.cc (library hydroid_testing).

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/diagnosis/diagnose.h"
#include "ident/generate/sensor.h"
#include "ident/simulation/rosenbrock.h"
#include "ident/system_fit/system_fit.h"
#include "ident/systems/builtin_system_templates.h"
#include "models/systems/actuator.h"
#include "models/systems/boom.h"

namespace hydroid::diagnosis::testing {

struct Noise {
  std::string signal;
  double sigma;
};

/// Experiment of system S (command `u` into the input `command`, u or theta_ref; other declared
/// inputs held at `constants`, recorded exactly) from the reference integrator plus sensor noise.
template <typename S>
Experiment synthesize(const S& system, const std::vector<double>& params, const std::function<double(double)>& u,
                      double duration, double rate, const std::vector<Noise>& noise, std::uint64_t seed,
                      const std::string& label, const std::map<std::string, double>& constants = {},
                      const std::string& command = "u") {
  const std::size_t oversampling = 4;
  const std::size_t n = static_cast<std::size_t>(std::llround(duration * rate));
  std::vector<double> fine_t, fine_u;
  for (std::size_t k = 0; k <= n * oversampling; ++k) {
    fine_t.push_back(static_cast<double>(k) / (rate * oversampling));
    fine_u.push_back(u(fine_t.back()));
  }
  const SystemDeclaration& d = S::declaration();
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  for (const auto& input : d.inputs) {
    names.push_back(input.name);
    if (input.name == command)
      columns.push_back(fine_u);
    else if (constants.count(input.name) != 0)
      columns.push_back(std::vector<double>(fine_t.size(), constants.at(input.name)));
    else
      columns.emplace_back();  // not read in this mode
  }
  InputTable table(names, fine_t, columns);
  if (!table.Finalize().empty()) throw std::logic_error("input table");
  RosenbrockOptions ro;
  ro.abs_tolerance = 1e-7;
  ro.rel_tolerance = 1e-7;
  ro.max_step = 1.0 / (rate * oversampling);
  Trajectory<double> out;
  const SimulationStatus st = simulate_rosenbrock(system, params.data(), table, fine_t, ro, &out);
  if (!st.ok) throw std::runtime_error("reference simulation failed: " + st.message);
  Experiment e;
  e.path = label;
  for (std::size_t k = 0; k <= n; ++k) e.time.push_back(fine_t[k * oversampling]);
  e.sample_period = 1.0 / rate;
  Signal su;
  su.name = command;
  su.si_unit = d.inputs[d.input_index(command)].unit;
  for (std::size_t k = 0; k <= n; ++k) su.values.push_back(fine_u[k * oversampling]);
  e.signals.push_back(su);
  for (const auto& [name, value] : constants) {
    Signal sc;
    sc.name = name;
    sc.si_unit = d.inputs[d.input_index(name)].unit;
    sc.values.assign(n + 1, value);
    e.signals.push_back(sc);
  }
  for (std::size_t j = 0; j < noise.size(); ++j) {
    const std::size_t o = d.output_index(noise[j].signal);
    SensorSpec sensor;
    sensor.noise = noise[j].sigma;
    Signal s;
    s.name = noise[j].signal;
    s.si_unit = d.outputs[o].unit;
    s.noise_std = noise[j].sigma;
    s.values = apply_sensor(sensor, fine_t, out.output_signal(o), oversampling, seed * 131 + j);
    e.signals.push_back(s);
  }
  return e;
}

/// Estimation input: multisine of four tones (peak ~0.08) -- crosses v = 0 often, moves a few mm.
std::function<double(double)> estimation_input(double amplitude);

/// Validation input: other tones, and a hold at u = 0 in the middle.
std::function<double(double)> validation_input(double amplitude, double duration);

/// Raised-cosine ramp from 0 (t <= 0) to 1 (t >= rise): C^1, so the reference's fine input grid and
/// the fit's interpolation of the samples agree when `rise` spans several samples.
double smooth_ramp(double t, double rise);

/// Doublets of command steps on top of `base`: at t0 + k period a step to +h_k for `width`, to -h_k
/// for `width`, back to 0 (no net flow, so the piston returns), edges `rise` long; h_k cycles
/// through `heights` (several sizes: a slew limit lags a large step more than a small one, a
/// transport delay lags both alike).
std::function<double(double)> with_doublets(std::function<double(double)> base, std::vector<double> heights,
                                            double t0, double period, double width, double rise);

/// One case: system parameters with the hidden effects' parameters set, experiments and setup.
struct Case {
  std::string name;
  std::vector<Effect> hidden;
  std::map<std::string, double> truth;  ///< hidden effect parameters
  system_fit::SystemFitSetup setup;
};

/// The table defaults of `d` with `off_start` (truth values of the baseline's free parameters,
/// away from their start) and then `hidden_truth` (the hidden effects' parameters) set.
std::vector<double> case_parameters(const SystemDeclaration& d, const std::map<std::string, double>& off_start,
                                    const std::map<std::string, double>& hidden_truth);

/// The set of `effects`, switched on.
EffectSet effect_set(const std::vector<Effect>& effects);

/// A free parameter with start and bounds [SI].
fit::ParameterSpec free_parameter(const std::string& name, double start, double lower, double upper);

/// The baseline matches every noisy channel with its noise as sigma.
void match_signals(const std::vector<Noise>& noise, system_fit::SystemFitSetup* setup);

/// An actuator case on given commands: `hidden` effects on with parameters `truth` (others at the
/// table defaults). Baseline: no effects; free valve.flow_coefficient and cylinder.bulk_modulus.
Case actuator_case(const std::string& name, const std::vector<Effect>& hidden,
                   const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
                   const std::function<double(double)>& estimation_command,
                   const std::function<double(double)>& validation_command);

/// The actuator case on the standard commands (estimation_input(0.025), validation_input(0.03)),
/// both scaled by `input_scale` (1: the estimation multisine peaks at ~0.07, y moves ~19 mm).
Case actuator_case(const std::string& name, const std::vector<Effect>& hidden,
                   const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
                   double input_scale = 1.0);

/// A boom case (open loop, measured pS = 200 bar, pT = 2 bar): `hidden` effects on with
/// parameters `truth`. Baseline: no effects (rigid lines, no friction); free the P->A and P->B
/// nominal flows (the truth's are 5 % off the start). Signals y, pA, pB with the bundled boom
/// sensors' noise (20 um, 0.05 bar). Commands estimation_input(0.06) and validation_input(0.07)
/// scaled by `input_scale` (1: peak ~0.17, valve openings of ~3 %, ~7 l/min; 3: peak ~0.5, ~16 %,
/// ~30 l/min, for the effects of flow: line and supply losses). boom_case_in_mode: the same rig in
/// `mode` with the given commands into `command` (u or theta_ref).
Case boom_case_in_mode(const std::string& name, const std::vector<Effect>& hidden,
                       const std::map<std::string, double>& truth, const std::string& mode,
                       const std::string& command, const std::function<double(double)>& estimation_command,
                       const std::function<double(double)>& validation_command, double duration, double rate,
                       std::uint64_t seed);

/// The open-loop boom case on the standard commands (see boom_case_in_mode).
Case boom_case(const std::string& name, const std::vector<Effect>& hidden,
               const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
               double input_scale = 1.0);

/// Staircase reference of the closed-loop boom: from `theta0` [rad], a step of `steps[k]` [rad] every
/// `period` s (the reference report's step tests), each edge a raised-cosine ramp `rise` s long.
std::function<double(double)> staircase(double theta0, std::vector<double> steps, double period, double rise);

/// A closed-loop boom case (P control on theta, staircase references around -50 deg; pS = 200 bar,
/// pT = 2 bar): as boom_case, with theta_ref the input instead of u.
Case boom_closed_loop_case(const std::string& name, const std::vector<Effect>& hidden,
                           const std::map<std::string, double>& truth, double duration, double rate,
                           std::uint64_t seed);

/// Uniform in [lo, hi] from a seeded engine (the "random but clear" magnitude of a hidden effect).
double draw(std::uint64_t seed, double lo, double hi);

}  // namespace hydroid::diagnosis::testing
