#include "tests/testing/synthetic_case.h"

#include <cmath>
#include <random>

namespace hydroid::diagnosis::testing {

std::function<double(double)> estimation_input(double amplitude) {
  return [amplitude](double t) {
    return amplitude * (std::sin(2 * M_PI * 0.7 * t) + 0.8 * std::sin(2 * M_PI * 1.9 * t + 1.0) +
                        0.6 * std::sin(2 * M_PI * 3.7 * t + 2.0) + 0.4 * std::sin(2 * M_PI * 7.3 * t + 0.5));
  };
}

std::function<double(double)> validation_input(double amplitude, double duration) {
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

double smooth_ramp(double t, double rise) {
  if (t <= 0.0) return 0.0;
  if (t >= rise) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / rise));
}

std::function<double(double)> with_doublets(std::function<double(double)> base, std::vector<double> heights,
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

std::vector<double> case_parameters(const SystemDeclaration& d, const std::map<std::string, double>& off_start,
                                    const std::map<std::string, double>& hidden_truth) {
  std::vector<double> p;
  for (const auto& row : d.parameters) p.push_back(row.default_value);
  for (const auto& [k, v] : off_start) p[d.parameter_index(k)] = v;
  for (const auto& [k, v] : hidden_truth) p[d.parameter_index(k)] = v;
  return p;
}

EffectSet effect_set(const std::vector<Effect>& effects) {
  EffectSet on;
  for (Effect e : effects) on.set(e);
  return on;
}

fit::ParameterSpec free_parameter(const std::string& name, double start, double lower, double upper) {
  fit::ParameterSpec q;
  q.name = name;
  q.free = true;
  q.start = start;
  q.lower = lower;
  q.upper = upper;
  return q;
}

void match_signals(const std::vector<Noise>& noise, system_fit::SystemFitSetup* setup) {
  for (const auto& n : noise) {
    fit::SignalSpec s;
    s.name = n.signal;
    s.sigma = n.sigma;
    setup->signals.push_back(s);
  }
  setup->solver.max_iterations = 40;
}

Case actuator_case(const std::string& name, const std::vector<Effect>& hidden,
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

Case actuator_case(const std::string& name, const std::vector<Effect>& hidden,
                   const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
                   double input_scale) {
  return actuator_case(name, hidden, truth, duration, rate, seed, estimation_input(0.025 * input_scale),
                       validation_input(0.03 * input_scale, duration));
}

Case boom_case_in_mode(const std::string& name, const std::vector<Effect>& hidden,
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

Case boom_case(const std::string& name, const std::vector<Effect>& hidden,
               const std::map<std::string, double>& truth, double duration, double rate, std::uint64_t seed,
               double input_scale) {
  return boom_case_in_mode(name, hidden, truth, "open_loop", "u", estimation_input(0.06 * input_scale),
                           validation_input(0.07 * input_scale, duration), duration, rate, seed);
}

std::function<double(double)> staircase(double theta0, std::vector<double> steps, double period, double rise) {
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

Case boom_closed_loop_case(const std::string& name, const std::vector<Effect>& hidden,
                           const std::map<std::string, double>& truth, double duration, double rate,
                           std::uint64_t seed) {
  const double theta0 = -50.0 * M_PI / 180.0, deg = M_PI / 180.0;
  return boom_case_in_mode(name, hidden, truth, "closed_loop", "theta_ref",
                           staircase(theta0, {8 * deg, -12 * deg, 4 * deg, 6 * deg, -6 * deg}, 1.5, 0.1),
                           staircase(theta0, {-5 * deg, 10 * deg, -3 * deg, -7 * deg}, 1.8, 0.15), duration, rate, seed);
}

double draw(std::uint64_t seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
}  // namespace hydroid::diagnosis::testing
