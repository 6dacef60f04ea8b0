#pragma once
// Synthetic diagnosis cases: an experiment of a system with hidden effect(s) on, made by the
// Rosenbrock reference integrator on a grid 4x finer than the samples with the generator's sensor
// model (ident/generate/sensor.h: seeded white noise), a validation experiment with a different
// input, and a baseline setup without the hidden effect(s). Shared by tests/diagnosis and
// tests/diagnosis_long and bench/diagnose.cc.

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
inline std::function<double(double)> estimation_input(double amplitude) {
  return [amplitude](double t) {
    return amplitude * (std::sin(2 * M_PI * 0.7 * t) + 0.8 * std::sin(2 * M_PI * 1.9 * t + 1.0) +
                        0.6 * std::sin(2 * M_PI * 3.7 * t + 2.0) + 0.4 * std::sin(2 * M_PI * 7.3 * t + 0.5));
  };
}

/// Validation input: other tones, and a hold at u = 0 in the middle.
inline std::function<double(double)> validation_input(double amplitude, double duration) {
  return [amplitude, duration](double t) {
    // Faded in and out of the hold with raised cosines over `fade`: a jump in u would be placed
    // differently by the reference's fine input grid and by the fit's sample-rate interpolation.
    const double a = 0.45 * duration, b = 0.55 * duration, fade = 0.05 * duration;
    double envelope = 1.0;
    if (t > a && t < b) envelope = 0.0;
    else if (t > a - fade && t <= a) envelope = 0.5 * (1.0 + std::cos(M_PI * (t - (a - fade)) / fade));
    else if (t >= b && t < b + fade) envelope = 0.5 * (1.0 - std::cos(M_PI * (t - b) / fade));
    return envelope * amplitude *
           (std::sin(2 * M_PI * 1.1 * t + 0.3) + 0.7 * std::sin(2 * M_PI * 2.9 * t + 2.2) +
            0.5 * std::sin(2 * M_PI * 5.3 * t + 1.4));
  };
}

/// Raised-cosine ramp from 0 (t <= 0) to 1 (t >= rise): C^1, so the reference's fine input grid and
/// the fit's interpolation of the samples agree when `rise` spans several samples.
inline double smooth_ramp(double t, double rise) {
  if (t <= 0.0) return 0.0;
  if (t >= rise) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / rise));
}

/// Doublets of command steps on top of `base`: at t0 + k period a step to +h_k for `width`, to -h_k
/// for `width`, back to 0 (no net flow, so the piston returns), edges `rise` long; h_k cycles
/// through `heights` (several sizes: a slew limit lags a large step more than a small one, a
/// transport delay lags both alike).
inline std::function<double(double)> with_doublets(std::function<double(double)> base, std::vector<double> heights,
                                                   double t0, double period, double width, double rise) {
  return [=](double t) {
    double u = base(t);
    for (std::size_t k = 0;; ++k) {
      const double start = t0 + static_cast<double>(k) * period;
      if (start > t) break;
      const double h = heights[k % heights.size()];
      u += h * (smooth_ramp(t - start, rise) - 2.0 * smooth_ramp(t - start - width, rise) +
                smooth_ramp(t - start - 2.0 * width, rise));
    }
    return u;
  };
}

/// One case: system parameters with the hidden effects' parameters set, experiments and setup.
struct Case {
  std::string name;
  std::vector<Effect> hidden;
  std::map<std::string, double> truth;  ///< hidden effect parameters
  system_fit::SystemFitSetup setup;
};

/// The table defaults of `d` with `off_start` (truth values of the baseline's free parameters,
/// away from their start) and then `hidden_truth` (the hidden effects' parameters) set.
inline std::vector<double> case_parameters(const SystemDeclaration& d, const std::map<std::string, double>& off_start,
                                           const std::map<std::string, double>& hidden_truth) {
  std::vector<double> p;
  for (const auto& row : d.parameters) p.push_back(row.default_value);
  for (const auto& [k, v] : off_start) p[d.parameter_index(k)] = v;
  for (const auto& [k, v] : hidden_truth) p[d.parameter_index(k)] = v;
  return p;
}

inline EffectSet effect_set(const std::vector<Effect>& effects) {
  EffectSet on;
  for (Effect e : effects) on.set(e);
  return on;
}

inline fit::ParameterSpec free_parameter(const std::string& name, double start, double lower, double upper) {
  fit::ParameterSpec q;
  q.name = name;
  q.free = true;
  q.start = start;
  q.lower = lower;
  q.upper = upper;
  return q;
}

/// The baseline matches every noisy channel with its noise as sigma.
inline void match_signals(const std::vector<Noise>& noise, system_fit::SystemFitSetup* setup) {
  for (const auto& n : noise) {
    fit::SignalSpec s;
    s.name = n.signal;
    s.sigma = n.sigma;
    setup->signals.push_back(s);
  }
  setup->solver.max_iterations = 40;
}

/// An actuator case on given commands: `hidden` effects on with parameters `truth` (others at the
/// table defaults). Baseline: no effects; free valve.flow_coefficient and cylinder.bulk_modulus.
inline Case actuator_case(const std::string& name, const std::vector<Effect>& hidden,
                          const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
                          const std::function<double(double)>& estimation_command,
                          const std::function<double(double)>& validation_command) {
  Case c{name, hidden, truth, {}};
  // The truth differs from the baseline's start in the free parameters too.
  const std::vector<double> p = case_parameters(
      ActuatorSystem::declaration(), {{"valve.flow_coefficient", 4.3e-6}, {"cylinder.bulk_modulus", 1.25e9}}, truth);
  const ActuatorSystem truth_system(effect_set(hidden));
  const std::vector<Noise> noise{{"y", 1e-5}, {"pA", 2e4}, {"pB", 2e4}};
  c.setup.options.system = "actuator";
  c.setup.estimation.push_back(
      synthesize(truth_system, p, estimation_command, duration, rate, noise, seed, name + "/estimation"));
  c.setup.validation.push_back(
      synthesize(truth_system, p, validation_command, duration, rate, noise, seed + 1, name + "/validation"));
  c.setup.parameters = {free_parameter("valve.flow_coefficient", 4.0e-6, 2e-6, 8e-6),
                        free_parameter("cylinder.bulk_modulus", 1.4e9, 0.7e9, 2.5e9)};
  match_signals(noise, &c.setup);
  return c;
}

/// The actuator case on the standard commands (estimation_input(0.025), validation_input(0.03)),
/// both scaled by `input_scale` (1: the estimation multisine peaks at ~0.07, y moves ~19 mm).
inline Case actuator_case(const std::string& name, const std::vector<Effect>& hidden,
                          const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
                          double input_scale = 1.0) {
  return actuator_case(name, hidden, truth, duration, rate, seed, estimation_input(0.025 * input_scale),
                       validation_input(0.03 * input_scale, duration));
}

/// A boom case (open loop, measured pS = 200 bar, pT = 2 bar): `hidden` effects on with
/// parameters `truth`. Baseline: no effects (rigid lines, no friction); free the P->A and P->B
/// nominal flows (the truth's are 5 % off the start). Signals y, pA, pB with the bundled boom
/// sensors' noise (20 um, 0.05 bar). Commands estimation_input(0.06) and validation_input(0.07)
/// scaled by `input_scale` (1: peak ~0.17, valve openings of ~3 %, ~7 l/min; 3: peak ~0.5, ~16 %,
/// ~30 l/min, for the effects of flow: line and supply losses). boom_case_in_mode: the same rig in
/// `mode` with the given commands into `command` (u or theta_ref).
inline Case boom_case_in_mode(const std::string& name, const std::vector<Effect>& hidden,
                              const std::map<std::string, double>& truth, const std::string& mode,
                              const std::string& command, const std::function<double(double)>& estimation_command,
                              const std::function<double(double)>& validation_command, double duration, double rate,
                              std::uint64_t seed) {
  Case c{name, hidden, truth, {}};
  const std::vector<double> p = case_parameters(
      BoomSystem::declaration(), {{"valve.nominal_flow_PA", 0.0007}, {"valve.nominal_flow_PB", 0.00064}}, truth);
  const BoomSystem truth_system(effect_set(hidden), mode);
  const std::map<std::string, double> supply{{"pS", 2.0e7}, {"pT", 2.0e5}};
  const std::vector<Noise> noise{{"y", 2e-5}, {"pA", 5e3}, {"pB", 5e3}};
  c.setup.options.system = "boom";
  c.setup.options.mode = mode;
  c.setup.estimation.push_back(synthesize(truth_system, p, estimation_command, duration, rate, noise, seed,
                                          name + "/estimation", supply, command));
  c.setup.validation.push_back(synthesize(truth_system, p, validation_command, duration, rate, noise, seed + 1,
                                          name + "/validation", supply, command));
  for (const char* flow : {"valve.nominal_flow_PA", "valve.nominal_flow_PB"})
    c.setup.parameters.push_back(free_parameter(flow, 0.0006667, 0.0003, 0.0015));
  match_signals(noise, &c.setup);
  return c;
}

inline Case boom_case(const std::string& name, const std::vector<Effect>& hidden,
                      const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
                      double input_scale = 1.0) {
  return boom_case_in_mode(name, hidden, truth, "open_loop", "u", estimation_input(0.06 * input_scale),
                           validation_input(0.07 * input_scale, duration), duration, rate, seed);
}

/// Staircase reference of the closed-loop boom: from `theta0` [rad], a step of `steps[k]` [rad] every
/// `period` s (the reference report's step tests), each edge a raised-cosine ramp `rise` s long.
inline std::function<double(double)> staircase(double theta0, std::vector<double> steps, double period, double rise) {
  return [=](double t) {
    double theta = theta0;
    for (std::size_t k = 0;; ++k) {
      const double start = period * static_cast<double>(k + 1);
      if (start > t) break;
      theta += steps[k % steps.size()] * smooth_ramp(t - start, rise);
    }
    return theta;
  };
}

/// A closed-loop boom case (P control on theta, staircase references around -50 deg; pS = 200 bar,
/// pT = 2 bar): as boom_case, with theta_ref the input instead of u.
inline Case boom_closed_loop_case(const std::string& name, const std::vector<Effect>& hidden,
                                  const std::map<std::string, double>& truth, double duration, double rate,
                                  std::uint64_t seed) {
  const double theta0 = -50.0 * M_PI / 180.0, deg = M_PI / 180.0;
  return boom_case_in_mode(name, hidden, truth, "closed_loop", "theta_ref",
                           staircase(theta0, {8 * deg, -12 * deg, 4 * deg, 6 * deg, -6 * deg}, 1.5, 0.1),
                           staircase(theta0, {-5 * deg, 10 * deg, -3 * deg, -7 * deg}, 1.8, 0.15), duration, rate, seed);
}

/// Uniform in [lo, hi] from a seeded engine (the "random but clear" magnitude of a hidden effect).
inline double draw(std::uint64_t seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace hydroid::diagnosis::testing
