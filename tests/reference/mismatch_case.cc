#include "tests/reference/mismatch_case.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <set>
#include <stdexcept>

#include "ident/params/parameter_set.h"
#include "tests/diagnosis/case_checks.h"
#include "tests/reference/actuator_reference.h"
#include "tests/reference/boom_reference.h"
#include "tests/reference/recorder.h"

namespace hydroid::diagnosis::testing {
namespace {

using reference::ActuatorReference;
using reference::BoomReference;

const double kBoomInitialAngle = -50.0 * M_PI / 180.0;

/// Sensors as today's matrix (synthetic_case.h), the pressures behind anti-alias filters: the
/// transducer amplifiers of a DAQ sampling at 4-5x the record rate (1 kHz for the boom, 2 kHz for
/// the actuator), corner at 0.4 of that rate.
struct RigSensors {
  std::vector<Noise> noise;
  double filter_cutoff;  ///< [Hz]
};

RigSensors sensors_of(const std::string& rig) {
  if (rig == "boom") return {{{"y", 2e-5}, {"pA", 5e3}, {"pB", 5e3}}, 400.0};
  return {{{"y", 1e-5}, {"pA", 2e4}, {"pB", 2e4}}, 800.0};
}

/// `f` faded in over `rise` with a raised cosine: the rig starts at rest under a zero command.
std::function<double(double)> faded_in(std::function<double(double)> f, double rise) {
  return [f, rise](double t) { return smooth_ramp(t, rise) * f(t); };
}

/// A staircase of joint-angle references (held), offsets from the initial angle in degrees.
std::function<double(double)> staircase(std::vector<std::pair<double, double>> steps_deg) {
  return [steps_deg](double t) {
    double offset = 0.0;
    for (const auto& [at, deg] : steps_deg)
      if (t >= at) offset = deg;
    return kBoomInitialAngle + offset * M_PI / 180.0;
  };
}

std::set<std::string> effect_names(const std::vector<Effect>& effects) {
  std::set<std::string> names;
  for (Effect e : effects) names.insert(effect_name(e));
  return names;
}

/// hydroid's declaration of the rig's system.
const SystemDeclaration& declaration_of(const std::string& rig) {
  return rig == "boom" ? BoomSystem::declaration() : ActuatorSystem::declaration();
}

/// One recording as a hydroid experiment: the held command (hold zero_order, as declared in a
/// configuration's experiment entry), the constant supply of the boom, the measured signals.
Experiment to_experiment(const reference::Recording& rec, const SystemDeclaration& d, const std::string& label,
                         const std::map<std::string, double>& constants) {
  Experiment e;
  e.path = label;
  e.time = rec.time;
  e.sample_period = rec.time[1] - rec.time[0];
  e.uniform_sampling = true;
  Signal command;
  command.name = rec.command_name;
  command.si_unit = d.inputs[d.input_index(rec.command_name)].unit;
  command.values = rec.command;
  command.hold = InputHold::zero_order;
  command.hold_source = "configuration";
  e.signals.push_back(command);
  for (const auto& [name, value] : constants) {
    Signal s;
    s.name = name;
    s.si_unit = d.inputs[d.input_index(name)].unit;
    s.values.assign(rec.time.size(), value);
    e.signals.push_back(s);
  }
  for (const auto& [name, values] : rec.measured) {
    Signal s;
    s.name = name;
    s.si_unit = d.outputs[d.output_index(name)].unit;
    s.values = values;
    s.noise_std = rec.sigma.at(name);
    e.signals.push_back(s);
  }
  return e;
}

/// The rig's data sheet as a hydroid parameter file: hydroid's table, every parameter the
/// reference knows set to its nominal value.
ParameterSet nominal_file(const std::string& rig, const std::map<std::string, double>& nominal) {
  const SystemDeclaration& d = declaration_of(rig);
  ParameterSet set = make_parameter_set(rig, d.parameters.data(), d.parameters.size());
  for (const auto& [name, value] : nominal)
    if (const auto i = d.find_parameter(name)) set.set(name, value, d.parameters[*i].unit);
  set.source_path = rig + " reference data sheet";
  return set;
}

Quantity parameter(const std::string& name) {
  return {name, [name](const auto& value) { return value(name); }};
}

double series(double a, double b) { return a * b / std::sqrt(a * a + b * b); }

std::vector<MismatchSpec> build_cases() {
  std::vector<MismatchSpec> c;
  auto add = [&](MismatchSpec s) { c.push_back(std::move(s)); };
  // Boom: open loop with measured pS = 200 bar, pT = 2 bar, 3 s at 250 Hz; magnitudes drawn as in
  // tests/diagnosis/diagnose_boom_test.cc. Flow effects on 5x the standard command.
  add({"boom coulomb", "boom", {Effect::coulomb_friction}, {{"friction.coulomb_force", draw(111, 4000.0, 8000.0)}}, 111});
  add({"boom delay", "boom", {Effect::transport_delay}, {{"valve.delay", draw(112, 0.015, 0.04)}}, 112});
  {
    const double scale = draw(113, 0.8, 1.6);
    add({"boom null leakage", "boom", {Effect::valve_null_leakage},
         {{"valve.null_leakage_PA", 5.86e-4 * scale}, {"valve.null_leakage_PB", 5.86e-4 * scale},
          {"valve.null_leakage_AT", 1.15e-3 * scale}, {"valve.null_leakage_BT", 1.15e-3 * scale}},
         113});
  }
  add({"boom stribeck", "boom", {Effect::stribeck_friction},
       {{"friction.static_force", draw(114, 6000.0, 10000.0)}, {"friction.stribeck_velocity", draw(115, 0.006, 0.015)}},
       114});
  add({"boom viscous", "boom", {Effect::viscous_friction}, {{"friction.viscous_coefficient", draw(116, 2e4, 4e4)}}, 116});
  {
    const double modulus = draw(117, 3e8, 5e8);
    add({"boom hose compliance", "boom", {Effect::hose_compliance},
         {{"hose_A.bulk_modulus", modulus}, {"hose_B.bulk_modulus", modulus}}, 117});
  }
  {
    const double K = draw(118, 1.2e-6, 2e-6);
    add({"boom pressure losses", "boom", {Effect::pressure_losses},
         {{"hose_A.flow_coefficient", K}, {"hose_B.flow_coefficient", K}}, 118, 5.0});
  }
  add({"boom internal leakage", "boom", {Effect::internal_leakage},
       {{"cylinder.internal_leakage", draw(119, 4e-13, 8e-13)}}, 119});
  add({"boom supply drop", "boom", {Effect::supply_pressure_drop},
       {{"supply.flow_coefficient", draw(120, 0.8e-6, 1.2e-6)}}, 120, 5.0});
  add({"boom control", "boom", {}, {}, 121});
  {
    MismatchSpec s{"boom control, closed loop", "boom", {}, {}, 122};
    s.closed_loop = true;
    add(s);
  }
  {
    MismatchSpec s{"boom coulomb+leakage", "boom", {Effect::coulomb_friction, Effect::internal_leakage},
                   {{"friction.coulomb_force", draw(123, 4000.0, 8000.0)},
                    {"cylinder.internal_leakage", draw(124, 4e-13, 8e-13)}},
                   123};
    s.max_accepted = 2;
    add(s);
  }

  // Actuator: 2 s at 400 Hz; magnitudes drawn as in tests/diagnosis and tests/diagnosis_long.
  add({"actuator coulomb", "actuator", {Effect::coulomb_friction}, {{"friction.coulomb_force", draw(101, 1500.0, 3000.0)}}, 101});
  add({"actuator delay", "actuator", {Effect::transport_delay}, {{"valve.delay", draw(102, 4e-3, 8e-3)}}, 102});
  add({"actuator internal leakage", "actuator", {Effect::internal_leakage},
       {{"cylinder.leakage_coefficient", draw(103, 3e-11, 6e-11)}}, 103});
  add({"actuator viscous", "actuator", {Effect::viscous_friction},
       {{"friction.viscous_coefficient", draw(104, 1.2e4, 1.8e4)}}, 104});
  add({"actuator control", "actuator", {}, {}, 105});
  add({"actuator null leakage", "actuator", {Effect::valve_null_leakage}, {{"valve.null_opening", draw(203, 4e-3, 8e-3)}}, 203});
  add({"actuator bleed", "actuator", {Effect::cross_port_bleed}, {{"cylinder.bleed_coefficient", draw(204, 1.5e-7, 3e-7)}}, 204});
  add({"actuator overlap", "actuator", {Effect::valve_overlap}, {{"valve.overlap", draw(205, 0.02, 0.04)}}, 205});
  {
    MismatchSpec s{"actuator slew limit", "actuator", {Effect::slew_rate_limit},
                   {{"valve.slew_rate_limit", draw(207, 100.0, 200.0)}}, 207};
    s.step_doublets = true;
    add(s);
  }
  {
    // Kb and Kf only enter through Kl = Kb Kf / sqrt(Kb^2 + Kf^2) (eqs. 14-15).
    MismatchSpec s{"actuator pressure losses", "actuator", {Effect::pressure_losses},
                   {{"manifold.flow_coefficient", draw(208, 0.6e-6, 1.2e-6)}}, 208};
    s.asserted = {{"series loss coefficient Kl", [](const auto& v) {
                     return series(v("valve.body_coefficient"), v("manifold.flow_coefficient"));
                   }}};
    add(s);
  }
  {
    // Below the mount and pushrod resonances only the series stiffness Km Kp / (Km + Kp) shows.
    MismatchSpec s{"actuator mount compliance", "actuator", {Effect::mount_compliance},
                   {{"mount.stiffness", draw(209, 2e8, 4e8)}}, 209, 2.0};
    s.asserted = {{"series stiffness Km Kp / (Km + Kp)", [](const auto& v) {
                     return 1.0 / (1.0 / v("mount.stiffness") + 1.0 / v("pushrod.stiffness"));
                   }}};
    add(s);
  }
  {
    // The data fix the pump flow and the gas stiffness n Ps / Vs, Vs = P0 V0 / Ps (eqs. 20-21).
    MismatchSpec s{"actuator supply drop", "actuator", {Effect::supply_pressure_drop},
                   {{"pump.flow", draw(210, 0.5e-3, 0.8e-3)}}, 210, 2.0};
    s.asserted = {parameter("pump.flow"), {"gas stiffness n Ps / Vs [Pa/m^3]", [](const auto& v) {
                                             const double ps = v("supply.pressure");
                                             return v("accumulator.polytropic_index") * ps /
                                                    (v("accumulator.precharge_pressure") * v("accumulator.volume") / ps);
                                           }}};
    add(s);
  }
  add({"actuator control 2", "actuator", {}, {}, 206});
  {
    MismatchSpec s{"actuator coulomb+leakage", "actuator", {Effect::coulomb_friction, Effect::internal_leakage},
                   {{"friction.coulomb_force", draw(201, 1500.0, 3000.0)},
                    {"cylinder.leakage_coefficient", draw(202, 3e-11, 6e-11)}},
                   201};
    s.max_accepted = 3;
    add(s);
  }
  return c;
}

}  // namespace

const std::vector<MismatchSpec>& mismatch_cases() {
  static const std::vector<MismatchSpec> cases = build_cases();
  return cases;
}

const MismatchSpec& mismatch_spec(const std::string& name) {
  std::string known;
  for (const auto& s : mismatch_cases()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw std::out_of_range("no mismatch case '" + name + "'; known: " + known);
}

const std::vector<std::string>& default_label_cases() {
  static const std::vector<std::string> names{"boom control", "boom coulomb", "actuator coulomb"};
  return names;
}

std::string test_name(const std::string& name) {
  std::string out;
  for (char ch : name) out += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return out;
}

double reference_value(const MismatchSpec& spec, const std::string& name) {
  if (const auto it = spec.truth.find(name); it != spec.truth.end()) return it->second;
  const auto nominal = spec.rig == "boom" ? BoomReference::nominal_values() : ActuatorReference::nominal_values();
  return nominal.at(name);
}

RecordShape record_shape(const MismatchSpec& spec) {
  if (spec.rig == "boom") return {3.0, 250.0};
  return spec.step_doublets ? RecordShape{1.5, 2000.0} : RecordShape{2.0, 400.0};
}

Case mismatch_case(const MismatchSpec& spec) {
  const RecordShape shape = record_shape(spec);
  const RigSensors rig_sensors = sensors_of(spec.rig);
  const SystemDeclaration& d = declaration_of(spec.rig);
  reference::RecordingOptions o;
  o.duration = shape.duration;
  o.rate = shape.rate;
  o.filter_cutoff = rig_sensors.filter_cutoff;
  for (const Noise& n : rig_sensors.noise) o.sensors.push_back({n.signal, n.sigma, n.signal != "y"});

  std::function<double(double)> estimation, validation;
  const double rise = 0.1;  // [s] fade-in of the commands
  std::map<std::string, double> constants;
  Case c{spec.name, spec.hidden, spec.truth, {}};
  c.setup.options.system = spec.rig;
  if (spec.rig == "boom") {
    constants = {{"pS", 2.0e7}, {"pT", 2.0e5}};
    c.setup.options.mode = spec.closed_loop ? "closed_loop" : "open_loop";
    if (spec.closed_loop) {
      estimation = staircase({{0.3, -5.0}, {1.0, 3.0}, {1.8, -8.0}, {2.4, -2.0}});
      validation = staircase({{0.4, -3.0}, {1.2, -7.0}, {2.0, 2.0}});
    } else {
      estimation = faded_in(estimation_input(0.06 * spec.input_scale), rise);
      validation = faded_in(validation_input(0.07 * spec.input_scale, shape.duration), rise);
    }
    // Issue 14 item 6: hydroid interpolates the opening tables with a monotone cubic by default;
    // the reference (and Simulink) linearly. Once the "opening_interpolation" model option lands
    // (branch expcfg), these cases configure it:
    //   c.setup.options.<opening interpolation> = "linear";   ("opening_interpolation": "linear")
    // Until then they run against the cubic default, and the tables' difference is part of the
    // mismatch (docs/diagnose.md, "Mismatch matrix").
    for (const char* flow : {"valve.nominal_flow_PA", "valve.nominal_flow_PB"})
      c.setup.parameters.push_back(free_parameter(flow, 0.0006667, 0.0003, 0.0015));
  } else {
    if (spec.step_doublets) {  // as tests/diagnosis_long's slew case
      estimation = with_doublets(faded_in(estimation_input(0.025), rise), {0.1, 0.3, -0.2, 0.25}, 0.1, 0.25, 0.01, 0.004);
      validation = with_doublets(faded_in(validation_input(0.03, shape.duration), rise), {0.25, -0.15, 0.3, -0.2},
                                 0.05, 0.3, 0.012, 0.004);
    } else {
      estimation = faded_in(estimation_input(0.025 * spec.input_scale), rise);
      validation = faded_in(validation_input(0.03 * spec.input_scale, shape.duration), rise);
    }
    c.setup.parameters = {free_parameter("valve.flow_coefficient", 4.0e-6, 2e-6, 8e-6),
                          free_parameter("cylinder.bulk_modulus", 1.4e9, 0.7e9, 2.5e9)};
  }

  auto record_one = [&](const std::function<double(double)>& command, std::uint64_t seed, const std::string& label) {
    o.seed = seed;
    if (spec.rig == "boom") {
      BoomReference rig(spec.truth, effect_names(spec.hidden), spec.closed_loop);
      rig.set_supply(constants.at("pS"), constants.at("pT"));
      return to_experiment(reference::record(rig, command, o), d, label, constants);
    }
    ActuatorReference rig(spec.truth, effect_names(spec.hidden));
    return to_experiment(reference::record(rig, command, o), d, label, constants);
  };
  c.setup.estimation.push_back(record_one(estimation, spec.seed, spec.name + "/estimation"));
  c.setup.validation.push_back(record_one(validation, spec.seed + 1, spec.name + "/validation"));
  c.setup.start = nominal_file(spec.rig, spec.rig == "boom" ? BoomReference::nominal_values()
                                                            : ActuatorReference::nominal_values());
  match_signals(rig_sensors.noise, &c.setup);
  return c;
}

void run_and_check(const MismatchSpec& spec, double tolerance) {
  const Case c = mismatch_case(spec);
  const DiagnosisResult r = run_case(c, spec.max_accepted);
  std::vector<Quantity> asserted = spec.asserted;
  if (asserted.empty())
    for (const auto& [name, truth] : spec.truth) asserted.push_back(parameter(name));

  // The table row: case | hidden | accepted | ranked first | parameter error | val. MS | verdict | time
  const Round& first = r.rounds.front();
  std::string hidden, found, errors;
  for (Effect e : spec.hidden) hidden += (hidden.empty() ? "" : "+") + std::string(effect_name(e));
  for (Effect e : r.accepted) found += (found.empty() ? "" : ", ") + std::string(effect_name(e));
  const std::string top = first.candidates.empty() ? "-" : effect_name(first.candidates.front().effect);
  for (const Quantity& q : asserted) {
    const double truth = q.of([&](const std::string& n) { return reference_value(spec, n); });
    const double estimate = q.of([&](const std::string& n) { return r.final_model.value(n); });
    errors += fmt::format("{}{} {:+.1f} %", errors.empty() ? "" : "; ", q.label, 100.0 * (estimate / truth - 1.0));
  }
  std::cout << fmt::format("| {} | {} | {} | {} | {} | {:.3g} → {:.3g} | {} | {:.0f} s |\n", spec.name,
                           hidden.empty() ? "(none)" : hidden, found.empty() ? "(none)" : found, top,
                           errors.empty() ? "—" : errors, first.current.validation_mean_square,
                           r.final_model.validation_mean_square, r.verdict, r.wall_seconds);

  if (spec.hidden.empty()) {
    EXPECT_TRUE(r.accepted.empty()) << r.verdict;
    EXPECT_NE(r.verdict_kind, Verdict::missing) << r.verdict;
    return;
  }
  if (spec.hidden.size() == 1) {
    expect_found_effect(c, r);
  } else {
    // Several hidden effects: each accepted (in any order), half the validation gap closed.
    for (Effect e : spec.hidden)
      EXPECT_NE(std::find(r.accepted.begin(), r.accepted.end(), e), r.accepted.end()) << effect_name(e);
    const ModelEvaluation& base = first.current;
    EXPECT_GT(base.mean_nrmse() - r.final_model.mean_nrmse(), 0.5 * (base.mean_nrmse() - base.mean_noise_nrmse()));
  }
  if (::testing::Test::HasFatalFailure()) return;
  for (const Quantity& q : asserted) {
    const double truth = q.of([&](const std::string& n) { return reference_value(spec, n); });
    const double estimate = q.of([&](const std::string& n) { return r.final_model.value(n); });
    EXPECT_NEAR(estimate, truth, tolerance * std::abs(truth)) << q.label;
  }
}

}  // namespace hydroid::diagnosis::testing
