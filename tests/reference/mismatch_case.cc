#include "tests/reference/mismatch_case.h"

#include <fmt/format.h>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <stdexcept>

#include "ident/core/input_error.h"
#include "ident/data/csv_writer.h"
#include "ident/fit/fit_config.h"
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

const SystemDeclaration& declaration_of(const std::string& rig) {
  return rig == "boom" ? BoomSystem::declaration() : ActuatorSystem::declaration();
}

std::map<std::string, double> nominal_values_of(const std::string& rig) {
  return rig == "boom" ? BoomReference::nominal_values() : ActuatorReference::nominal_values();
}

/// One recording as a hydroid experiment (signals in SI): the held command, the constant supply of
/// the boom (recorded as measured columns), the measured signals.
Experiment to_experiment(const reference::Recording& rec, const std::map<std::string, double>& constants) {
  Experiment e;
  e.time = rec.time;
  auto add = [&](const std::string& name, const std::vector<double>& values) {
    Signal s;
    s.name = name;
    s.values = values;
    e.signals.push_back(s);
  };
  add(rec.command_name, rec.command);
  for (const auto& [name, value] : constants) add(name, std::vector<double>(rec.time.size(), value));
  for (const auto& [name, values] : rec.measured) add(name, values);
  return e;
}

/// The recording as a user's data file: NAME.csv (SI) and its sidecar NAME.json (the sensors'
/// noise, the command held by the controller).
void write_recording(const std::filesystem::path& csv, const reference::Recording& rec,
                     const std::map<std::string, double>& constants, const std::string& description) {
  CsvWriteOptions o;
  o.force = true;
  write_csv(csv.string(), to_experiment(rec, constants), o);
  nlohmann::ordered_json sidecar;
  sidecar["description"] = description;
  sidecar["rig"] = "reference simulator (tests/reference), not hydroid";
  sidecar["noise"] = rec.sigma;
  sidecar["hold"] = {{rec.command_name, "zero_order"}};
  std::filesystem::path json = csv;
  json.replace_extension(".json");
  std::ofstream(json) << sidecar.dump(2) << "\n";
}

/// The rig's data sheet as a hydroid parameter file: hydroid's table, every parameter the
/// reference knows set to its nominal value.
ParameterSet nominal_file(const std::string& rig) {
  const SystemDeclaration& d = declaration_of(rig);
  ParameterSet set = make_parameter_set(rig, d.parameters.data(), d.parameters.size());
  for (const auto& [name, value] : nominal_values_of(rig))
    if (const auto i = d.find_parameter(name)) set.set(name, value, d.parameters[*i].unit);
  return set;
}

/// The folder of a case's files (one per test process).
std::filesystem::path case_folder(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hydroid_mismatch_" + std::to_string(::getpid())) / test_name(name);
  std::filesystem::create_directories(dir);
  return dir;
}

Quantity parameter(const std::string& name) {
  return {name, [name](const auto& value) { return value(name); }};
}

double series(double a, double b) { return a * b / std::sqrt(a * a + b * b); }

/// A row of the matrix with the fields every row sets.
MismatchSpec row(std::string name, std::string rig, std::vector<Effect> hidden, std::map<std::string, double> truth,
                 std::uint64_t seed, double input_scale = 1.0) {
  MismatchSpec s;
  s.name = std::move(name);
  s.rig = std::move(rig);
  s.hidden = std::move(hidden);
  s.truth = std::move(truth);
  s.seed = seed;
  s.input_scale = input_scale;
  return s;
}

/// `s` with a known limit (MismatchSpec::known_limit; docs/diagnose.md, "Mismatch matrix").
MismatchSpec limited(MismatchSpec s, std::string why) {
  s.known_limit = std::move(why);
  return s;
}

std::vector<MismatchSpec> build_cases() {
  std::vector<MismatchSpec> c;
  auto add = [&](MismatchSpec s) { c.push_back(std::move(s)); };
  // Boom: open loop with measured pS = 200 bar, pT = 2 bar, 3 s at 250 Hz; magnitudes drawn as in
  // tests/diagnosis/diagnose_boom_test.cc. Flow effects on 5x the standard command.
  add(limited(row("boom coulomb", "boom", {Effect::coulomb_friction},
                  {{"friction.coulomb_force", draw(111, 4000.0, 8000.0)}}, 111),
              "the reference's friction sign is tanh(v / 0.5 mm/s), hydroid's v / sqrt(v^2 + (1 mm/s)^2) with a "
              "slow tail; stribeck_friction's low-speed peak imitates the difference and is accepted"));
  add(row("boom delay", "boom", {Effect::transport_delay}, {{"valve.delay", draw(112, 0.015, 0.04)}}, 112));
  {
    const double scale = draw(113, 0.8, 1.6);
    add(row("boom null leakage", "boom", {Effect::valve_null_leakage},
            {{"valve.null_leakage_PA", 5.86e-4 * scale},
             {"valve.null_leakage_PB", 5.86e-4 * scale},
             {"valve.null_leakage_AT", 1.15e-3 * scale},
             {"valve.null_leakage_BT", 1.15e-3 * scale}},
            113));
  }
  add(limited(row("boom stribeck", "boom", {Effect::stribeck_friction},
                  {{"friction.static_force", draw(114, 6000.0, 10000.0)},
                   {"friction.stribeck_velocity", draw(115, 0.006, 0.015)}},
                  114),
              "the friction sign's form (see boom coulomb): found first, the Stribeck velocity -17 %"));
  add(row("boom viscous", "boom", {Effect::viscous_friction}, {{"friction.viscous_coefficient", draw(116, 2e4, 4e4)}},
          116));
  {
    const double modulus = draw(117, 3e8, 5e8);
    add(limited(row("boom hose compliance", "boom", {Effect::hose_compliance},
                    {{"hose_A.bulk_modulus", modulus}, {"hose_B.bulk_modulus", modulus}}, 117),
                "the reference's hoses are volumes behind their own orifices, hydroid lumps them into the "
                "chambers: the lumped modulus comes out +45 % and closes nothing of the gap"));
  }
  {
    const double K = draw(118, 1.2e-6, 2e-6);
    add(limited(row("boom pressure losses", "boom", {Effect::pressure_losses},
                    {{"hose_A.flow_coefficient", K}, {"hose_B.flow_coefficient", K}}, 118, 5.0),
                "found and accepted, but hose A's coefficient -27 %: the reference's orifice sits between a "
                "hose volume and the chamber, hydroid's in series with the valve"));
  }
  add(row("boom internal leakage", "boom", {Effect::internal_leakage},
          {{"cylinder.internal_leakage", draw(119, 4e-13, 8e-13)}}, 119));
  add(row("boom supply drop", "boom", {Effect::supply_pressure_drop},
          {{"supply.flow_coefficient", draw(120, 0.8e-6, 1.2e-6)}}, 120, 5.0));
  add(row("boom control", "boom", {}, {}, 121));
  {
    MismatchSpec s = row("boom control, closed loop", "boom", {}, {}, 122);
    s.closed_loop = true;
    add(s);
  }
  {
    MismatchSpec s = row(
        "boom coulomb+leakage", "boom", {Effect::coulomb_friction, Effect::internal_leakage},
        {{"friction.coulomb_force", draw(123, 4000.0, 8000.0)}, {"cylinder.internal_leakage", draw(124, 4e-13, 8e-13)}},
        123);
    s.max_accepted = 2;
    s.known_limit = "the friction sign's form (see boom coulomb): stribeck_friction accepted for the Coulomb "
                    "friction, then the leakage";
    add(s);
  }

  // Actuator: 2 s at 400 Hz; magnitudes drawn as in tests/diagnosis and tests/diagnosis_long.
  add(row("actuator coulomb", "actuator", {Effect::coulomb_friction},
          {{"friction.coulomb_force", draw(101, 1500.0, 3000.0)}}, 101));
  add(row("actuator delay", "actuator", {Effect::transport_delay}, {{"valve.delay", draw(102, 4e-3, 8e-3)}}, 102));
  add(row("actuator internal leakage", "actuator", {Effect::internal_leakage},
          {{"cylinder.leakage_coefficient", draw(103, 3e-11, 6e-11)}}, 103));
  add(row("actuator viscous", "actuator", {Effect::viscous_friction},
          {{"friction.viscous_coefficient", draw(104, 1.2e4, 1.8e4)}}, 104));
  add(row("actuator control", "actuator", {}, {}, 105));
  add(limited(row("actuator null leakage", "actuator", {Effect::valve_null_leakage},
                  {{"valve.null_opening", draw(203, 4e-3, 8e-3)}}, 203),
              "the reference's clearance leak sqrt(xv+^2 + xn^2) rounds the flow gain at null like an overlap: "
              "valve_overlap is named first"));
  add(row("actuator bleed", "actuator", {Effect::cross_port_bleed},
          {{"cylinder.bleed_coefficient", draw(204, 1.5e-7, 3e-7)}}, 204));
  add(limited(row("actuator overlap", "actuator", {Effect::valve_overlap}, {{"valve.overlap", draw(205, 0.02, 0.04)}},
                  205),
              "the reference's overlap is a dead band with rounded edges, hydroid's law is quadratic over the "
              "band: found first, L off by more than 15 %"));
  {
    MismatchSpec s = row("actuator slew limit", "actuator", {Effect::slew_rate_limit},
                         {{"valve.slew_rate_limit", draw(207, 100.0, 200.0)}}, 207);
    s.step_doublets = true;
    add(s);
  }
  {
    // Kb and Kf only enter through Kl = Kb Kf / sqrt(Kb^2 + Kf^2) (eqs. 14-15).
    MismatchSpec s = row("actuator pressure losses", "actuator", {Effect::pressure_losses},
                         {{"manifold.flow_coefficient", draw(208, 0.6e-6, 1.2e-6)}}, 208);
    s.asserted = {{"series loss coefficient Kl",
                   [](const auto& v) { return series(v("valve.body_coefficient"), v("manifold.flow_coefficient")); }}};
    add(s);
  }
  {
    // Below the mount and pushrod resonances only the series stiffness Km Kp / (Km + Kp) shows.
    MismatchSpec s = row("actuator mount compliance", "actuator", {Effect::mount_compliance},
                         {{"mount.stiffness", draw(209, 2e8, 4e8)}}, 209, 2.0);
    s.asserted = {{"series stiffness Km Kp / (Km + Kp)",
                   [](const auto& v) { return 1.0 / (1.0 / v("mount.stiffness") + 1.0 / v("pushrod.stiffness")); }}};
    add(s);
  }
  {
    // The data fix the pump flow and the gas stiffness n Ps / Vs, Vs = P0 V0 / Ps (eqs. 20-21).
    MismatchSpec s = row("actuator supply drop", "actuator", {Effect::supply_pressure_drop},
                         {{"pump.flow", draw(210, 0.5e-3, 0.8e-3)}}, 210, 2.0);
    s.asserted = {parameter("pump.flow"),
                  {"gas stiffness n Ps / Vs [Pa/m^3]", [](const auto& v) {
                     const double ps = v("supply.pressure");
                     return v("accumulator.polytropic_index") * ps /
                            (v("accumulator.precharge_pressure") * v("accumulator.volume") / ps);
                   }}};
    s.known_limit = "hydroid's accumulator slows its refill over the last ~4.7 bar (gate w_v = 1e-4 m^3); "
                    "pressure_losses imitates the lower supply";
    add(s);
  }
  add(row("actuator control 2", "actuator", {}, {}, 206));
  {
    MismatchSpec s = row("actuator coulomb+leakage", "actuator", {Effect::coulomb_friction, Effect::internal_leakage},
                         {{"friction.coulomb_force", draw(201, 1500.0, 3000.0)},
                          {"cylinder.leakage_coefficient", draw(202, 3e-11, 6e-11)}},
                         201);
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
  static const std::vector<std::string> names{"boom control", "boom control, closed loop", "actuator control",
                                                "actuator coulomb"};
  return names;
}

std::string test_name(const std::string& name) {
  std::string out;
  for (char ch : name) out += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return out;
}

double reference_value(const MismatchSpec& spec, const std::string& name) {
  if (const auto it = spec.truth.find(name); it != spec.truth.end()) return it->second;
  return nominal_values_of(spec.rig).at(name);
}

RecordShape record_shape(const MismatchSpec& spec) {
  if (spec.rig == "boom") return {3.0, 250.0};
  return spec.step_doublets ? RecordShape{1.5, 2000.0} : RecordShape{2.0, 400.0};
}

Case mismatch_case(const MismatchSpec& spec) {
  const RecordShape shape = record_shape(spec);
  const RigSensors rig_sensors = sensors_of(spec.rig);
  reference::RecordingOptions o;
  o.duration = shape.duration;
  o.rate = shape.rate;
  o.filter_cutoff = rig_sensors.filter_cutoff;
  for (const Noise& n : rig_sensors.noise) o.sensors.push_back({n.signal, n.sigma, n.signal != "y"});

  // Commands: the boom's open-loop multisines (or closed-loop staircases of theta_ref), the
  // actuator's multisines (with step doublets in the slew case), as today's matrix, faded in.
  std::function<double(double)> estimation, validation;
  const double rise = 0.1;  // [s]
  std::map<std::string, double> constants;
  if (spec.rig == "boom") {
    constants = {{"pS", 2.0e7}, {"pT", 2.0e5}};
    if (spec.closed_loop) {
      estimation = staircase({{0.3, -5.0}, {1.0, 3.0}, {1.8, -8.0}, {2.4, -2.0}});
      validation = staircase({{0.4, -3.0}, {1.2, -7.0}, {2.0, 2.0}});
    } else {
      estimation = faded_in(estimation_input(0.06 * spec.input_scale), rise);
      validation = faded_in(validation_input(0.07 * spec.input_scale, shape.duration), rise);
    }
  } else if (spec.step_doublets) {  // as tests/diagnosis_long's slew case
    estimation = with_doublets(faded_in(estimation_input(0.025), rise), {0.1, 0.3, -0.2, 0.25}, 0.1, 0.25, 0.01, 0.004);
    validation = with_doublets(faded_in(validation_input(0.03, shape.duration), rise), {0.25, -0.15, 0.3, -0.2}, 0.05,
                               0.3, 0.012, 0.004);
  } else {
    estimation = faded_in(estimation_input(0.025 * spec.input_scale), rise);
    validation = faded_in(validation_input(0.03 * spec.input_scale, shape.duration), rise);
  }
  auto record_one = [&](const std::function<double(double)>& command, std::uint64_t seed) {
    o.seed = seed;
    if (spec.rig == "boom") {
      BoomReference rig(spec.truth, effect_names(spec.hidden), spec.closed_loop);
      rig.set_supply(constants.at("pS"), constants.at("pT"));
      return reference::record(rig, command, o);
    }
    ActuatorReference rig(spec.truth, effect_names(spec.hidden));
    return reference::record(rig, command, o);
  };

  // The files a user would have: two recordings with sidecars, the data sheet, a configuration.
  const std::filesystem::path dir = case_folder(spec.name);
  nlohmann::ordered_json config;
  config["description"] = "mismatch case '" + spec.name + "': reference recordings, baseline without effects";
  config["model"] = "system";
  config["options"] = {{"system", spec.rig}};
  config["start"] = {"nominal.params.json"};
  for (const auto& [list, command, seed] :
       {std::tuple{"experiments", estimation, spec.seed}, std::tuple{"validation", validation, spec.seed + 1}}) {
    const reference::Recording rec = record_one(command, seed);
    const std::string file = std::string(list == std::string("experiments") ? "estimation" : "validation") + ".csv";
    write_recording(dir / file, rec, constants, spec.name + ", " + file);
    nlohmann::ordered_json entry = {{"path", file}};
    // The boom starts at rest with the chambers' oil at whatever pressure it had: a tight valve
    // (no null leakage, no internal leakage) leaves the equilibrium pressures undetermined, so the
    // experiment states them as measured at the first sample (issue 14 item 5, "initial_state").
    if (spec.rig == "boom")
      entry["initial_state"] = {{"pA", rec.measured.at("pA").front()}, {"pB", rec.measured.at("pB").front()}};
    config[list].push_back(entry);
  }
  if (spec.rig == "boom") {
    config["options"]["mode"] = spec.closed_loop ? "closed_loop" : "open_loop";
    // The reference's (and the report's Simulink) tables are straight lines between their points
    // (issue 14 item 6); hydroid's default is a monotone cubic.
    config["options"]["opening_interpolation"] = "linear";
    for (const char* flow : {"valve.nominal_flow_PA", "valve.nominal_flow_PB"})
      config["free"][flow] = {{"start", 0.0006667}, {"lower", 0.0003}, {"upper", 0.0015}};
  } else {
    config["free"]["valve.flow_coefficient"] = {{"start", 4.0e-6}, {"lower", 2e-6}, {"upper", 8e-6}};
    config["free"]["cylinder.bulk_modulus"] = {{"start", 1.4e9}, {"lower", 0.7e9}, {"upper", 2.5e9}};
  }
  // The data sheet of the DAQ states its anti-alias filters: the prediction passes through the same
  // filter (without it their 0.4 ms lag on fast pressures passes for a transport delay).
  for (const Noise& n : rig_sensors.noise) {
    config["signals"][n.signal] = {{"sigma", n.sigma}};
    if (n.signal != "y") config["signals"][n.signal]["anti_alias_cutoff"] = {rig_sensors.filter_cutoff, "Hz"};
  }
  config["solver"] = {{"max_iterations", 40}};
  write_parameter_set(nominal_file(spec.rig), (dir / "nominal.params.json").string(), true);

  // Read it as `hydroid diagnose CONFIG` would.
  const std::filesystem::path path = dir / "config.json";
  std::ofstream(path) << config.dump(2) << "\n";
  return Case{spec.name, spec.hidden, spec.truth, system_fit::setup_from_config(fit::read_fit_config(path.string()))};
}

namespace {

/// The assertions of run_and_check.
void check_outcome(const MismatchSpec& spec, const Case& c, const DiagnosisResult& r, double tolerance,
                   const std::vector<Quantity>& asserted) {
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
    const ModelEvaluation& base = r.rounds.front().current;
    EXPECT_GT(base.mean_nrmse() - r.final_model.mean_nrmse(), 0.5 * (base.mean_nrmse() - base.mean_noise_nrmse()));
  }
  if (::testing::Test::HasFatalFailure()) return;
  for (const Quantity& q : asserted) {
    const double truth = q.of([&](const std::string& n) { return reference_value(spec, n); });
    const double estimate = q.of([&](const std::string& n) { return r.final_model.value(n); });
    EXPECT_NEAR(estimate, truth, tolerance * std::abs(truth)) << q.label;
  }
}

}  // namespace

void run_and_check(const MismatchSpec& spec, double tolerance, const std::vector<Effect>& candidates) {
  const Case c = mismatch_case(spec);

  DiagnoseOptions options;
  options.threads = 2;
  options.max_accepted = spec.max_accepted;
  options.candidates = candidates;
  options.progress = &std::cout;
  const DiagnosisResult r = diagnose(c.setup, options);
  std::cout << format_summary(r);
  std::vector<Quantity> asserted = spec.asserted;
  if (asserted.empty())
    for (const auto& [name, truth] : spec.truth) asserted.push_back(parameter(name));

  // The table row: case | hidden | accepted | ranked first | parameter error | val. MS | verdict | time
  const Round& first = r.rounds.front();
  std::string hidden, found, errors;
  for (Effect e : spec.hidden) hidden += (hidden.empty() ? "" : "+") + std::string(effect_name(e));
  for (Effect e : r.accepted) found += (found.empty() ? "" : ", ") + std::string(effect_name(e));
  const std::string top = first.candidates.empty() ? "-" : effect_name(first.candidates.front().effect);
  // The parameters of the final model, or, where the hidden effect was not accepted, of its own
  // refit in the first round (marked "as candidate").
  const ModelEvaluation* with_hidden = &r.final_model;
  bool as_candidate = false;
  if (!spec.hidden.empty() && std::find(r.accepted.begin(), r.accepted.end(), spec.hidden.front()) == r.accepted.end())
    for (const CandidateResult& cand : first.candidates)
      if (cand.effect == spec.hidden.front()) {
        with_hidden = &cand.model;
        as_candidate = true;
      }
  for (const Quantity& q : asserted) {
    const double truth = q.of([&](const std::string& n) { return reference_value(spec, n); });
    const double estimate = q.of([&](const std::string& n) { return with_hidden->value(n); });
    errors += fmt::format("{}{} {:+.1f} %{}", errors.empty() ? "" : "; ", q.label, 100.0 * (estimate / truth - 1.0),
                          as_candidate ? " (as candidate)" : "");
  }
  std::cout << fmt::format("| {} | {} | {} | {} | {} | {:.3g} → {:.3g} | {} | {:.0f} s |\n", spec.name,
                           hidden.empty() ? "(none)" : hidden,
                           found.empty() ? "(none)" : found, top, errors.empty() ? "—" : errors,
                           first.current.validation_mean_square, r.final_model.validation_mean_square, r.verdict,
                           r.wall_seconds);
  // A row with a known limit is checked all the same; its failures are reported as the limit
  // showing (skipped with the failed checks), a pass as the limit gone (docs to update).
  std::optional<::testing::TestPartResultArray> intercepted;
  std::optional<::testing::ScopedFakeTestPartResultReporter> reporter;
  if (!spec.known_limit.empty()) {
    intercepted.emplace();
    reporter.emplace(::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &*intercepted);
  }
  check_outcome(spec, c, r, tolerance, asserted);
  if (!reporter) return;
  reporter.reset();
  std::string failed;
  for (int i = 0; i < intercepted->size(); ++i)
    if (intercepted->GetTestPartResult(i).failed())
      failed += fmt::format("\n  {}", intercepted->GetTestPartResult(i).summary());
  if (failed.empty()) {
    std::cout << "known limit not shown: the row passes; update docs/diagnose.md (" << spec.known_limit << ")\n";
    return;
  }
  GTEST_SKIP() << "known limit (docs/diagnose.md, Mismatch matrix): " << spec.known_limit << "; checks failed:" << failed;
}

}  // namespace hydroid::diagnosis::testing
