// hydroid tune [PARAMS.json] [--from DEG] [--to DEG] [--pS PA] [--duration S] [--step H]
//              [--initial-gain K] [--tolerance R] [--amplitude DEG] [--verbose]
// Ziegler–Nichols tuning of the boom's P controller by simulation (report §"CONTROLLER TUNING"):
// for the step from -> to and back, the critical gain (smallest |Kp| with a sustained oscillation of
// the joint angle, bisection on the gain) and the recommended 0.5 Kcrit, per direction, and the
// smaller-magnitude recommendation that suits both (as the report chooses). PARAMS (model "boom")
// supplies parameter values and effects; without it the boom defaults with every effect on are used.
// Bad input exits 2; no critical gain found (or a failed simulation setup) exits 3.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/command_registry.h"
#include "ident/control/boom_step.h"
#include "ident/control/ziegler_nichols.h"
#include "ident/core/input_error.h"
#include "ident/core/run_failure.h"
#include "ident/params/parameter_set.h"
#include "models/systems/boom.h"

namespace hydroid {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

struct TuneArgs {
  std::string params;
  double from_deg = -50.0;
  double to_deg = -115.0;
  double supply_pressure = 20e6;
  double duration = 12.0;
  double step = 1e-4;
  double initial_gain = 8.0;
  double tolerance = 0.01;
  double amplitude_deg = 0.2;
  bool verbose = false;
};

std::string format(const char* pattern, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, a);
  return buffer;
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  app.add_option("PARAMS", args->params,
                 "parameter file of model \"boom\" (values and effects); default: boom defaults, all effects on");
  app.add_option("--from", args->from_deg, "reference angle before the step [deg] (report: -50)");
  app.add_option("--to", args->to_deg, "reference angle after the step [deg] (report: -115); the step back is tuned too");
  app.add_option("--pS", args->supply_pressure, "constant supply pressure [Pa]")->check(CLI::PositiveNumber);
  app.add_option("--duration", args->duration, "simulated time per trial [s]; the oscillation is judged on its second half")
      ->check(CLI::PositiveNumber);
  app.add_option("--step", args->step, "RK4 integrator step [s]")->check(CLI::PositiveNumber);
  app.add_option("--initial-gain", args->initial_gain, "first trial |Kp| [1/rad]")->check(CLI::PositiveNumber);
  app.add_option("--tolerance", args->tolerance, "relative width of the final gain bracket")
      ->check(CLI::Range(1e-4, 0.5));
  app.add_option("--amplitude", args->amplitude_deg, "smallest sustained half peak-to-peak oscillation counted [deg]")
      ->check(CLI::PositiveNumber);
  app.add_flag("--verbose", args->verbose, "print every trial gain and its oscillation measure");
  return [args] {
    const SystemDeclaration& d = BoomSystem::declaration();
    std::vector<double> params;
    for (const auto& row : d.parameters) params.push_back(row.default_value);
    EffectSet effects;
    for (const auto& info : d.effects) effects.set(info.effect);
    std::string source = "boom defaults, all effects on";
    if (!args->params.empty()) {
      const ParameterSet set = read_parameter_set(args->params);
      if (set.model != "boom") {
        throw InputError(SourceLocation{args->params, 0, 0},
                         "\"model\" is \"" + set.model + "\"; hydroid tune tunes the \"boom\" system");
      }
      check_against_table(set, d.parameters.data(), d.parameters.size());
      for (std::size_t i = 0; i < d.parameters.size(); ++i) {
        if (const Parameter* p = set.find(d.parameters[i].name)) params[i] = p->value;
      }
      if (!set.effects.empty()) {
        effects = EffectSet{};
        for (const auto& [name, on] : set.effects) {
          const auto effect = effect_from_name(name);
          if (!effect) {
            throw InputError(SourceLocation{args->params, 0, 0},
                             "unknown effect \"" + name + "\"; known effects: " + all_effect_names());
          }
          effects.set(*effect, on);
        }
        const std::string unsupported = effects.unsupported_by(d);
        if (!unsupported.empty()) throw InputError(SourceLocation{args->params, 0, 0}, unsupported);
      }
      source = args->params;
    }

    std::cout << "hydroid tune: Ziegler-Nichols ultimate gain of the boom's P controller on theta\n"
              << "parameters: " << source << "\neffects: ";
    const auto names = effects.names();
    for (std::size_t i = 0; i < names.size(); ++i) std::cout << (i ? ", " : "") << names[i];
    std::cout << (names.empty() ? "(none)" : "") << "\n\n";

    struct Direction {
      double from, to;
      ZieglerNicholsResult result;
    };
    std::vector<Direction> directions = {{args->from_deg, args->to_deg, {}}, {args->to_deg, args->from_deg, {}}};
    bool all_found = true;
    for (Direction& dir : directions) {
      BoomStepOptions step;
      step.from = dir.from * kDegree;
      step.to = dir.to * kDegree;
      step.duration = args->duration;
      step.integrator_step = args->step;
      step.supply_pressure = args->supply_pressure;
      const std::string invalid = step.Validate();
      if (!invalid.empty()) throw InputError("tune: " + invalid);
      // u > 0 extends the cylinder and turns the arm in (theta decreases): stabilising gains are negative.
      ZieglerNicholsOptions zn;
      zn.initial_gain = args->initial_gain;
      zn.gain_sign = -1.0;
      zn.relative_tolerance = args->tolerance;
      zn.oscillation.amplitude_threshold = args->amplitude_deg * kDegree;
      auto simulate = [&](double gain, std::vector<double>* t, std::vector<double>* theta) {
        std::string message;
        return simulate_boom_step(params, effects, gain, step, t, theta, &message);
      };
      dir.result = find_critical_gain(simulate, step.t_step, zn);
      if (args->verbose) {
        std::cout << "step " << dir.from << " -> " << dir.to << " deg, trials:\n";
        for (const GainTrial& g : dir.result.trials) {
          std::cout << "  Kp " << format("%10.4f", g.gain) << " 1/rad  "
                    << (g.simulated ? (g.measure.sustained ? "oscillates" : "settles   ") : "diverged  ")
                    << "  amplitude " << format("%8.4f", g.measure.amplitude / kDegree) << " deg  crossings "
                    << g.measure.crossings << "  period " << format("%.3f", g.measure.period) << " s\n";
        }
      }
      all_found = all_found && dir.result.found;
    }

    std::cout << "step [deg]        critical gain Kcrit          period   recommended 0.5 Kcrit\n"
              << "                  [1/rad]      [1/deg]         [s]      [1/rad]      [1/deg]\n";
    for (const Direction& dir : directions) {
      std::cout << format("%6.1f", dir.from) << " -> " << format("%6.1f", dir.to) << "  ";
      if (!dir.result.found) {
        std::cout << "not found: " << dir.result.message << "\n";
        continue;
      }
      std::cout << format("%10.4f", dir.result.critical_gain) << "  " << format("%10.5f", dir.result.critical_gain * kDegree)
                << "   " << format("%8.3f", dir.result.period) << "   " << format("%10.4f", dir.result.recommended_gain)
                << "  " << format("%10.5f", dir.result.recommended_gain * kDegree) << "\n";
    }
    if (!all_found) throw RunFailure("tune: no critical gain found for at least one step direction (see above)");
    const ZieglerNicholsResult& a = directions[0].result;
    const ZieglerNicholsResult& b = directions[1].result;
    const double chosen = std::abs(a.recommended_gain) <= std::abs(b.recommended_gain) ? a.recommended_gain
                                                                                       : b.recommended_gain;
    std::cout << "\nrecommended for both directions (the smaller magnitude, as in the report): controller.proportional_gain = "
              << format("%.4f", chosen) << " 1/rad (" << format("%.5f", chosen * kDegree) << " 1/deg)\n";
    return 0;
  };
}

const bool registered = register_command(
    {"tune", "Ziegler-Nichols tuning of the boom's P controller by simulation (critical gain per step direction)",
     setup});

}  // namespace
}  // namespace hydroid
