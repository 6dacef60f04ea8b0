// The candidate loop of `hydroid diagnose` (diagnose.h).

#include "ident/diagnosis/diagnose.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/core/run_failure.h"
#include "ident/core/task_runner.h"
#include "ident/diagnosis/candidate_codec.h"
#include "ident/quality/fit_quality.h"
#include "ident/system_fit/system_fit.h"

namespace hydroid::diagnosis {

std::string DiagnoseOptions::Validate() const {
  if (threads < 1) return "threads must be >= 1";
  if (max_accepted < 0) return "max_accepted must be >= 0";
  if (!(bic_threshold >= 0.0)) return "bic_threshold must be >= 0";
  if (!(min_gain >= 0.0) || !(min_gap_closed >= 0.0)) return "min_gain and min_gap_closed must be >= 0";
  if (!(restart_chi2 >= 0.0) || !(restart_share >= 0.0)) return "restart_chi2 and restart_share must be >= 0";
  if (multistart_points < 0) return "multistart_points must be >= 0";
  if (!(noise_floor_factor >= 1.0)) return "noise_floor_factor must be >= 1 (the noise floor is 1 sigma^2)";
  if (!(missing_gap_share > 0.0 && missing_gap_share <= 1.0)) return "missing_gap_share must lie in (0, 1]";
  if (!(polish_step_box >= 0.0) || !std::isfinite(polish_step_box)) return "polish_step_box must be a finite number >= 0";
  if (!(magnitude_sigmas >= 0.0)) return "magnitude_sigmas must be >= 0";
  return "";
}

double ModelEvaluation::value(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return estimate[i];
  return std::numeric_limits<double>::quiet_NaN();
}

std::optional<double> ModelEvaluation::error(const std::string& name) const {
  for (std::size_t i = 0; i < free.size(); ++i)
    if (free[i] == name && i < standard_error.size()) return standard_error[i];
  return std::nullopt;
}

namespace {
/// Mean of f over the signals with variance beyond their noise (a held supply pressure's fit % is
/// noise against noise and would drag the mean towards 0 %).
template <typename F>
double mean_over(const std::vector<SignalMetrics>& v, F f) {
  double s = 0.0;
  int n = 0;
  for (const auto& m : v)
    if (!m.without_variance) {
      s += f(m);
      ++n;
    }
  return n > 0 ? s / n : 0.0;
}
}  // namespace

double ModelEvaluation::mean_fit_percent() const {
  return mean_over(validation, [](const SignalMetrics& m) { return m.fit_percent; });
}
double ModelEvaluation::mean_nrmse() const {
  return mean_over(validation, [](const SignalMetrics& m) { return m.nrmse; });
}
double ModelEvaluation::mean_noise_nrmse() const {
  return mean_over(validation, [](const SignalMetrics& m) { return m.noise_nrmse; });
}

DiagnosisResult diagnose_configuration(const fit::FitConfig& config, DiagnoseOptions options) {
  if (config.model != "system")
    throw config.locator.error("/model", "hydroid diagnose needs a whole-system fit configuration (\"model\": \"system\")");
  const system_fit::SystemFitSetup setup = system_fit::setup_from_config(config);
  options.candidate_settings = candidate_settings_from_config(config.json, setup.options.system, config.locator);
  return diagnose(setup, options);
}

std::vector<Effect> effects_from_names(const std::vector<std::string>& names, const std::string& what) {
  std::vector<Effect> effects;
  for (const auto& name : names) {
    const auto e = effect_from_name(name);
    if (!e) throw InputError(what + ": unknown effect '" + name + "'; effects: " + all_effect_names());
    effects.push_back(*e);
  }
  return effects;
}

std::string separating_experiment(Effect a, Effect b) {
  auto is = [&](Effect x, Effect y) { return (a == x && b == y) || (a == y && b == x); };
  using E = Effect;
  if (is(E::coulomb_friction, E::stribeck_friction))
    return "a slow ramp through v = 0 (speeds from 0.1 to 10 x the Stribeck velocity) separates coulomb_friction from "
           "stribeck_friction";
  if (is(E::coulomb_friction, E::viscous_friction) || is(E::stribeck_friction, E::viscous_friction))
    return "runs at several constant speeds (the friction-velocity curve) separate a constant from a velocity-"
           "proportional friction";
  if (is(E::internal_leakage, E::valve_null_leakage))
    return "hold phases with the valve at null at several load pressures: piston leakage moves the piston, null "
           "leakage drives both chambers towards the supply/return mean";
  if (is(E::internal_leakage, E::cross_port_bleed))
    return "holds at several load-pressure levels: laminar leakage grows linearly with pA - pB, a turbulent bleed "
           "with its square root";
  if (is(E::transport_delay, E::slew_rate_limit))
    return "small steps (a delay stays, a slew limit vanishes) against large fast steps";
  if (is(E::valve_overlap, E::valve_null_leakage))
    return "a slow command ramp through null at constant load: overlap gives a dead band, null leakage a smooth "
           "pressure crossover";
  if (is(E::hose_compliance, E::mount_compliance))
    return "an FRF up to the oil-column resonance with the load cell and the piston accelerometer";
  if (is(E::pressure_losses, E::supply_pressure_drop))
    return "measuring the supply pressure at the valve during high-flow motion";
  return std::string("a longer experiment exciting the regimes of ") + effect_name(a) + " and " + effect_name(b) +
         " separately";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Residuals and metrics of a fitted system model on experiments.
struct Evaluator {
  const system_fit::SystemFitSetup& setup;

  ModelEvaluation evaluate(const system_fit::SystemFitOutcome& out, const EffectSet& effects,
                           std::vector<DiagnosticData>* diagnostics) const {
    ModelEvaluation m;
    m.effects = effects;
    m.success = out.result.success;
    m.message = out.result.message;
    m.free = out.result.free_names;
    m.estimate = out.result.estimate;
    for (const auto& p : out.job.parameters) m.names.push_back(p.info.name);
    m.standard_error = out.result.standard_error;
    m.chi2 = 2.0 * out.result.cost;
    m.residuals = out.result.residuals;
    m.parameters = out.result.free_count;
    m.bic = m.chi2 + m.parameters * std::log(std::max(1, m.residuals));
    m.warnings = out.result.warnings;
    m.seconds = out.report.wall_seconds;
    m.fit_cost = fmt::format("{} it, {}, {} RK4 steps/sample{}, {} Jet runs {:.1f} s, {} double runs {:.1f} s",
                             out.report.iterations, system_fit::method_name(out.report.method), out.report.substeps,
                             out.report.segments > 0 ? fmt::format(", {} segments", out.report.segments) : "",
                             out.report.jet_simulations, out.report.jet_seconds, out.report.double_simulations,
                             out.report.double_seconds);
    try {
      m.parameter_set = system_fit::to_parameter_set(out);
    } catch (const std::exception&) {
      m.parameter_set.reset();
    }
    const auto* model = dynamic_cast<const system_fit::SystemModel*>(out.job.model.get());
    if (model == nullptr) return m;
    const SystemDeclaration& d = model->declaration();
    auto run = [&](const Experiment& e, bool validation, DiagnosticData* diag) {
      const system_fit::PreparedExperiment p = model->prepare(e, out.job.signals, {}, "");
      Trajectory<double> traj;
      model->simulate(p, m.estimate, &traj);
      const std::size_t n = p.time.size();
      double total = 0.0;
      std::size_t count = 0;
      for (const auto& ch : p.channels) {
        double sigma = 1.0;
        for (const auto& s : out.job.signals)
          if (s.name == ch.name) sigma = s.sigma;
        std::vector<double> pred(n, std::numeric_limits<double>::quiet_NaN()), res(n);
        system_fit::predict_channel(traj, ch, m.estimate.data(), p.time, 0,
                                    [&](std::size_t k, double y) { if (k < n) pred[k] = y; });
        for (std::size_t k = 0; k < n; ++k) {
          const double r = ch.measured[k] - pred[k];
          res[k] = std::isfinite(r) ? r : 1e3 * sigma;  // the divergence residual of the fit, in SI
        }
        const quality::ErrorMetrics em = quality::error_metrics(ch.measured, res, sigma);
        const double range = em.range > 0.0 ? em.range : 1.0;
        if (validation) {
          SignalMetrics q;
          q.experiment = e.path;
          q.signal = ch.name;
          q.unit = d.outputs[ch.output].unit;
          q.nrmse = em.rmse / range;
          q.without_variance = em.without_variance;
          q.fit_percent = em.fit_percent;
          q.noise_nrmse = sigma / range;
          q.mean_square = em.mean_square;
          m.validation.push_back(q);
          m.predictions.push_back({e.path, ch.name, q.unit, p.time, ch.measured, pred});
          total += em.mean_square * static_cast<double>(n);
          count += n;
        }
        if (diag) {
          diag->residual[ch.name] = res;
          diag->sigma[ch.name] = sigma;
          diag->units[ch.name] = d.outputs[ch.output].unit;
        }
      }
      if (diag) {
        diag->experiment = e.path;
        diag->time = p.time;
        for (std::size_t j = 0; j < d.outputs.size(); ++j) {
          std::vector<double> s(n, 0.0);
          for (std::size_t k = 0; k < n && k < traj.samples(); ++k) s[k] = traj.output(k, j);
          diag->simulated[d.outputs[j].name] = s;
        }
        if (const auto iu = d.find_input("u"); iu && *iu < p.inputs.values.size() && p.inputs.values[*iu].size() == n)
          diag->command = p.inputs.values[*iu];
      }
      return std::make_pair(total, count);
    };
    double total = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < setup.validation.size(); ++k) {
      DiagnosticData dd;
      const auto [t, c] = run(setup.validation[k], true, diagnostics && k == 0 ? &dd : nullptr);
      total += t;
      count += c;
      if (diagnostics && k == 0) diagnostics->push_back(std::move(dd));
    }
    if (diagnostics && !setup.estimation.empty()) {
      DiagnosticData dd;
      run(setup.estimation.front(), false, &dd);
      diagnostics->push_back(std::move(dd));
    }
    m.validation_mean_square = count > 0 ? total / static_cast<double>(count) : 0.0;
    return m;
  }
};

/// Search range of an effect parameter without configured bounds: [nominal / k, nominal x k].
constexpr double kEffectRange = 10.0;

/// `v` moved strictly inside [lo, hi], by 1e-3 of the width from either bound (a start on a bound
/// can stall the solver there; a fitted value that this moves ended on a bound).
double inside_bounds(double v, double lo, double hi) {
  const double margin = 1e-3 * (hi - lo);
  return std::min(std::max(v, lo + margin), hi - margin);
}

/// `v` ended on a bound of [lo, hi] in the sense the verdict reads (compensation()): within 1e-3 of
/// the width of either bound, except a lower bound of 0, where an effect vanishes (an absent part
/// of it, not a search that wants to go further).
bool on_search_bound(double v, double lo, double hi) {
  if (inside_bounds(v, lo, hi) == v) return false;
  return !(v < 0.5 * (lo + hi) && lo == 0.0);
}

/// `effect`'s parameters that every one of `estimates` (declaration order) puts on a search bound
/// of `setup` (on_search_bound), comma-separated; "" if none.
std::string effect_parameters_on_bound(const SystemDeclaration& d, Effect effect, const system_fit::SystemFitSetup& setup,
                                       const std::vector<const std::vector<double>*>& estimates) {
  const std::vector<std::string>& own = d.effect_info(effect)->parameters;
  std::string names;
  for (const auto& spec : setup.parameters) {
    const auto i = d.find_parameter(spec.name);
    if (!i || !spec.lower || !spec.upper || std::find(own.begin(), own.end(), spec.name) == own.end()) continue;
    const bool everywhere = std::all_of(estimates.begin(), estimates.end(), [&](const std::vector<double>* e) {
      return *i < e->size() && on_search_bound((*e)[*i], *spec.lower, *spec.upper);
    });
    if (everywhere) names += (names.empty() ? "" : ", ") + spec.name;
  }
  return names;
}

/// `setup`'s free parameters (those with both bounds) started at `estimate` (declaration order),
/// strictly inside their bounds: a refit goes on from where an earlier stage ended.
void start_at(const SystemDeclaration& d, const std::vector<double>& estimate, system_fit::SystemFitSetup* setup) {
  for (auto& spec : setup->parameters) {
    const auto i = d.find_parameter(spec.name);
    if (!spec.free || !i || !spec.lower || !spec.upper) continue;
    spec.start = inside_bounds(estimate[*i], *spec.lower, *spec.upper);
  }
}

/// Longest estimation record of `setup` [s].
double longest_record(const system_fit::SystemFitSetup& setup) {
  double record = 0.0;
  for (const auto& e : setup.estimation)
    if (!e.time.empty()) record = std::max(record, e.time.back() - e.time.front());
  return record;
}

/// The setup of a model with `effects` on, the free parameters started at `current`'s estimate, the
/// new effect's parameters free (started at `starts` or their current/table value).
system_fit::SystemFitSetup extended_setup(const SystemDeclaration& d, const system_fit::SystemFitSetup& base,
                                          const ModelEvaluation& current, std::optional<Effect> added,
                                          const std::map<std::string, double>& starts,
                                          const CandidateSettings& configured) {
  system_fit::SystemFitSetup s = base;
  s.options.effects = current.effects;
  auto bounds_of = [&](const fit::ParameterSpec& spec, double* lo, double* hi) {
    const auto i = d.find_parameter(spec.name);
    *lo = spec.lower ? *spec.lower : (i ? d.parameters[*i].lower : -1e300);
    *hi = spec.upper ? *spec.upper : (i ? d.parameters[*i].upper : 1e300);
  };
  auto clamp_start = [&](fit::ParameterSpec& spec, double v) {
    double lo, hi;
    bounds_of(spec, &lo, &hi);
    if (!std::isfinite(v)) return;
    spec.start = inside_bounds(v, lo, hi);
  };
  for (auto& spec : s.parameters)
    if (spec.free) clamp_start(spec, current.value(spec.name));
  if (added) {
    s.options.effects.set(*added);
    const EffectInfo* info = d.effect_info(*added);
    for (const auto& name : info->parameters) {
      auto it = std::find_if(s.parameters.begin(), s.parameters.end(),
                             [&](const fit::ParameterSpec& p) { return p.name == name; });
      if (it == s.parameters.end()) {
        fit::ParameterSpec spec;
        spec.name = name;
        spec.pointer = "/free";
        s.parameters.push_back(spec);
        it = s.parameters.end() - 1;
      }
      // Bounds: the table's, narrowed to a factor kEffectRange around the nominal value unless the
      // configuration gives them (the table bounds of e.g. a mount stiffness span four decades, and
      // the step rule at their corners would make every refit crawl). A table lower bound of 0 is
      // kept: there the effect vanishes (delay, leakage, friction force), so the extended model
      // nests the current one, as the likelihood-ratio and F statistics assume.
      // Configured bounds (the "diagnose" block) replace any other.
      const ParameterSearch* given_search = nullptr;
      if (const auto ce = configured.find(*added); ce != configured.end())
        if (const auto cp = ce->second.find(name); cp != ce->second.end()) given_search = &cp->second;
      if (given_search && given_search->lower) it->lower = given_search->lower;
      if (given_search && given_search->upper) it->upper = given_search->upper;
      if (!it->lower || !it->upper) {
        const ParameterInfo& row = d.parameters[d.parameter_index(name)];
        const double nominal = row.default_value > 0.0 ? row.default_value : row.scale;
        if (!it->lower) it->lower = row.lower == 0.0 ? 0.0 : std::max(row.lower, nominal / kEffectRange);
        if (!it->upper) it->upper = std::min(row.upper, nominal * kEffectRange);
      }
      const bool was_free = std::find(current.free.begin(), current.free.end(), name) != current.free.end();
      // Start: `starts` (the diagnostics' or a restart's), else the current estimate when the
      // parameter is already free (the accepted model), else a configured start, else the
      // configuration's/table's value.
      const bool configured_start = given_search && given_search->start;
      const double given = was_free ? current.value(name)
                           : configured_start ? *given_search->start
                           : !it->start       ? current.value(name)
                                              : *it->start;
      it->free = true;
      double v = starts.count(name) ? starts.at(name) : given;
      if (!std::isfinite(v)) v = d.parameters[d.parameter_index(name)].default_value;
      clamp_start(*it, v);
    }
  }
  return s;
}

/// At most this many segments per record in the segmented fit of a resonance-shifting candidate
/// (each segment adds a state block: a 10 s actuator record at one 30 Hz period per segment would
/// be a 300-block problem). The boom's 3 s at 9.4 Hz then has 0.2 s segments, ~2 periods, which
/// still reach the truth's basin (tests/diagnosis/diagnose_boom_test.cc HoseCompliance).
constexpr double kMaxResonanceSegments = 15.0;

/// Iterations of that segmented fit at most: it finds the basin, the polish that follows converges
/// (uncapped, a 2.5 s actuator part with 15 segments ran its 40 iterations for 96 s, 4 RK4 steps
/// per sample and the segment states widening every Jet).
constexpr int kResonanceSegmentedIterations = 12;

/// Score above which a residual spectral peak counts as a resonance (diagnostics.cc spectral_peak:
/// ~3 units per white-noise spread above the white-noise expectation).
constexpr double kResonanceScore = 9.0;

/// Effects that move a resonance (a line's or a mount's stiffness against a mass) declare its
/// frequency parameters (EffectInfo::frequency_parameters). The simulation-error cost of such a
/// stiffness has a minimum at every alignment of the model's oscillation with the data's, so one
/// local solve from the nominal start can stop in the wrong one (the boom's hose compliance did: one
/// hose at its bound, a nominal flow 26 % off).
///
/// Fits `setup`; for a resonance-shifting `effect` with a resonance seen in the residuals at
/// `resonance_frequency` [Hz] (0: none seen), also by multiple shooting on segments of one period of
/// it, where the cost has one minimum per segment instead of one per cycle alignment, polished by a
/// refit of `setup`'s own method from that estimate. Returns the outcome with the lowest estimation
/// cost (both costs from `setup`'s method) and leaves its setup in `setup`.
system_fit::SystemFitOutcome fit_candidate(const system_fit::SystemFitEntry& fits, const SystemDeclaration& d, Effect effect, double resonance_frequency,
                                           system_fit::SystemFitSetup* setup, std::string* stage = nullptr) {
  system_fit::SystemFitOutcome best = fits.fit(*setup);
  if (d.effect_info(effect)->frequency_parameters.empty() || !(resonance_frequency > 0.0)) return best;
  // Only when the direct refit shows the wrong basin: a parameter that sets the resonance's
  // frequency ended on a bound (the boom hose case: hose_B at 2e9). A damping on its bound only
  // says how much of the mode the data show; the segmented fit then ended where the direct refit
  // had (the actuator's mount on a record with a hidden delay: both dampings on a bound, then 25 s
  // segmented and 20 s polish for the same estimate). A refit inside its bounds stands (and costs no segmented
  // fit: on a 10 s actuator record that is ~70 s).
  std::string bound_names;  // the frequency parameters on a bound
  const std::vector<std::string>& names = d.effect_info(effect)->frequency_parameters;
  for (const auto& spec : setup->parameters) {
    const auto i = d.find_parameter(spec.name);
    if (!i || !spec.lower || !spec.upper || std::find(names.begin(), names.end(), spec.name) == names.end()) continue;
    const double v = best.result.estimate[*i];
    if (inside_bounds(v, *spec.lower, *spec.upper) != v) bound_names += (bound_names.empty() ? "" : ", ") + spec.name;
  }
  if (best.result.success && bound_names.empty()) return best;
  if (stage)
    *stage += bound_names.empty()
                  ? fmt::format("direct refit failed ({} it, {:.1f} s)", best.report.iterations, best.report.wall_seconds)
                  : fmt::format("direct refit ({} it, {:.1f} s) ended with {} on a bound", best.report.iterations,
                                best.report.wall_seconds, bound_names);
  try {
    system_fit::SystemFitSetup segmented = *setup;
    segmented.options.method = system_fit::Method::kMultipleShooting;
    segmented.solver.max_iterations = std::min(segmented.solver.max_iterations, kResonanceSegmentedIterations);
    segmented.options.segment_duration = std::max(1.0 / resonance_frequency, longest_record(*setup) / kMaxResonanceSegments);
    const system_fit::SystemFitOutcome rough = fits.fit(segmented);
    if (stage)
      *stage += fmt::format("; segmented second fit ({} segments, {} it, {:.1f} s)", rough.report.segments,
                            rough.report.iterations, rough.report.wall_seconds);
    if (!rough.result.success) return best;
    system_fit::SystemFitSetup polish = *setup;
    start_at(d, rough.result.estimate, &polish);
    system_fit::SystemFitOutcome out = fits.fit(polish);
    if (out.result.success && (!best.result.success || out.result.cost < best.result.cost)) {
      best = std::move(out);
      *setup = std::move(polish);
    }
  } catch (const std::exception&) {
    // The segmented fit is a second opinion; if it fails, the direct refit stands.
  }
  return best;
}

/// Duration of the coarse stage of a candidate refit on `setup`'s records (0: fitted whole).
double coarse_duration(const system_fit::SystemFitSetup& setup, const DiagnoseOptions& o) {
  const double record = longest_record(setup);
  const double coarse = std::max(o.coarse_minimum, o.coarse_share * record);
  return o.coarse_share > 0.0 && record >= 2.0 * coarse ? coarse : 0.0;
}

/// `setup` with each estimation record cut to its leading `duration` seconds and no validation
/// (the coarse stage is a start, not evaluated).
system_fit::SystemFitSetup leading_part(const system_fit::SystemFitSetup& setup, double duration) {
  system_fit::SystemFitSetup part = setup;
  for (auto& e : part.estimation) {
    std::size_t n = 0;
    while (n < e.time.size() && e.time[n] - e.time.front() <= duration) ++n;
    e = e.leading(n);
  }
  part.validation.clear();
  return part;
}

/// The current model on the coarse stage's records: what a candidate's coarse fit must beat.
struct CoarseReference {
  double duration = 0.0;  ///< [s] of the leading part (0: no coarse stage)
  double chi2 = 0.0;
  int residuals = 0;
  int parameters = 0;
  double full_chi2 = 0.0;  ///< the current model on the whole records
  int full_residuals = 0;
};

/// fit_candidate on `setup`, coarse to fine (DiagnoseOptions::coarse_share): on the leading part of
/// each estimation record first, then polished on the whole records from that estimate: a probe of
/// polish_probe_iterations, continued to convergence only when it is significant against `reference`.
/// Leaves the setup of the returned outcome in `setup`; `stage` says what was done.
system_fit::SystemFitOutcome fit_coarse_to_fine(const system_fit::SystemFitEntry& fits, const SystemDeclaration& d, Effect effect, double resonance_frequency,
                                                const DiagnoseOptions& o, const CoarseReference& reference,
                                                system_fit::SystemFitSetup* setup, std::string* stage) {
  stage->clear();
  if (!(reference.duration > 0.0)) return fit_candidate(fits, d, effect, resonance_frequency, setup, stage);
  system_fit::SystemFitSetup part = leading_part(*setup, reference.duration);
  const system_fit::SystemFitOutcome rough = fit_candidate(fits, d, effect, resonance_frequency, &part, stage);
  system_fit::SystemFitSetup polish = *setup;
  if (rough.result.success) {
    start_at(d, rough.result.estimate, &polish);
    polish.options.step_box = o.polish_step_box;
    const double coarse_bic = 2.0 * rough.result.cost - reference.chi2 +
                              (rough.result.free_count - reference.parameters) *
                                  std::log(std::max(1, reference.residuals));
    *stage += fmt::format("{}coarse stage on the leading {:.3g} s: dBIC {:+.1f}, {} it", stage->empty() ? "" : "; ",
                          reference.duration, coarse_bic, rough.report.iterations);
    // Lost likelihood against the model it extends (which it contains) on the leading part: its
    // search ended in a worse basin, and the longer record is a harder surface for the same start.
    // Evaluated on the whole records at that estimate, not crawled on (the actuator's mount
    // compliance without a compliant mount: chi^2 +3e3 on the leading 2.5 s, then 5 polish
    // iterations at 3 RK4 steps per sample for 45 % of the diagnosis' wall time, ending at dBIC
    // +1.6e4). Its dBIC is then an upper bound, as a stopped polish's is.
    if (o.skip_polish_after_coarse_loss && 2.0 * rough.result.cost > reference.chi2) {
      polish.solver.max_iterations = 0;
      *stage += fmt::format("; chi^2 {:+.1f} against the current model there: evaluated on the whole records, not polished",
                            2.0 * rough.result.cost - reference.chi2);
      system_fit::SystemFitOutcome at_coarse = fits.fit(polish);
      *setup = std::move(polish);
      return at_coarse;
    }
    if (o.polish_probe_iterations > 0 && o.polish_probe_iterations < polish.solver.max_iterations) {
      const int full_iterations = polish.solver.max_iterations;
      polish.solver.max_iterations = o.polish_probe_iterations;
      system_fit::SystemFitOutcome probe = fits.fit(polish);
      const double full_bic = 2.0 * probe.result.cost - reference.full_chi2 +
                              (probe.result.free_count - reference.parameters) *
                                  std::log(std::max(1, reference.full_residuals));
      if (!probe.result.success || probe.report.iterations < polish.solver.max_iterations ||
          full_bic > -o.bic_threshold) {
        if (probe.report.iterations >= polish.solver.max_iterations)
          *stage += fmt::format("; polish stopped after {} it: dBIC {:+.1f}, not significant", polish.solver.max_iterations,
                                full_bic);
        *setup = std::move(polish);
        return probe;
      }
      // Still on a search bound after the coarse fit and the probe: the verdict reports it as
      // compensating (compensation()) unless the polish leaves the bound, which 5 iterations on the
      // whole records did not; crawling on to convergence there cost the closed-loop boom's null
      // leakage and Stribeck candidates 19 and 14 s of a 64 s diagnosis, both ending on the bound.
      // Its dBIC is then that of the stopped polish, an upper bound.
      if (o.stop_polish_on_bound) {
        const std::string pinned =
            effect_parameters_on_bound(d, effect, polish, {&rough.result.estimate, &probe.result.estimate});
        if (!pinned.empty()) {
          *stage += fmt::format("; polish stopped after {} it: dBIC {:+.1f}, {} on a search bound after the coarse "
                                "stage and the probe",
                                polish.solver.max_iterations, full_bic, pinned);
          *setup = std::move(polish);
          return probe;
        }
      }
      *stage += fmt::format("; dBIC {:+.1f} after {} polish it: polished to convergence", full_bic,
                            polish.solver.max_iterations);
      polish.solver.max_iterations = full_iterations;
      start_at(d, probe.result.estimate, &polish);
    }
  } else {
    *stage += "coarse stage failed (" + rough.result.message + "): fitted on the whole records";
  }
  system_fit::SystemFitOutcome out = fits.fit(polish);
  *setup = std::move(polish);
  return out;
}

/// Starts of a restart: the point at share `q` in (0, 1) of each of `names`' search range in
/// `setup` (geometric for a positive range, and from upper/1000 for a range from 0, so that the
/// decades of a coefficient are sampled; linear for a range through 0).
std::map<std::string, double> multistart_point(const system_fit::SystemFitSetup& setup,
                                               const std::vector<std::string>& names, double q) {
  std::map<std::string, double> out;
  for (const auto& spec : setup.parameters) {
    if (std::find(names.begin(), names.end(), spec.name) == names.end() || !spec.lower || !spec.upper) continue;
    const double lo = *spec.lower, hi = *spec.upper;
    if (hi > 0.0 && lo >= 0.0) {
      const double from = std::max(lo, 1e-3 * hi);
      out[spec.name] = from * std::pow(hi / from, q);
    } else {
      out[spec.name] = lo + q * (hi - lo);
    }
  }
  return out;
}

/// Why a fitted candidate stands in for other model error rather than being found (empty: it
/// does not): an effect parameter on its search bound (except a lower bound of 0, where the
/// effect vanishes: an absent part of it), or outside its table's physical range (bounds
/// configured wider than the table).
std::string compensation(const SystemDeclaration& d, const CandidateResult& c, const system_fit::SystemFitSetup& used) {
  for (const auto& p : c.parameters) {
    const ParameterInfo& row = d.parameters[d.parameter_index(p.name)];
    // Outside by more than rounding: a value on the range's end is "on its bound" (below), not outside.
    const double slack = 1e-9 * (row.upper - row.lower);
    if (p.value < row.lower - slack || p.value > row.upper + slack)
      return fmt::format("{} = {:.6g} {} lies {} its physical range [{:.4g}, {:.4g}]", p.name, p.value, p.unit,
                         p.value < row.lower ? "below" : "above", row.lower, row.upper);
    for (const auto& spec : used.parameters) {
      if (spec.name != p.name || !spec.lower || !spec.upper) continue;
      const double lo = *spec.lower, hi = *spec.upper;
      if (!on_search_bound(p.value, lo, hi)) continue;
      return fmt::format("{} = {:.4g} {} ended on its search bound [{:.4g}, {:.4g}] (configure it in \"diagnose\": "
                         "{{\"candidates\": ...}} if the rig may lie beyond)",
                         p.name, p.value, p.unit, lo, hi);
    }
  }
  return "";
}

/// Why a candidate's size is not resolved (DiagnoseOptions::magnitude_sigmas), "" if it is: every
/// parameter at which the effect vanishes lies within k standard errors of 0.
std::string unresolved_magnitude(const CandidateResult& c, const DiagnoseOptions& o) {
  std::string within;
  for (const EffectParameter& p : c.parameters) {
    if (!p.vanishes_at_zero) continue;
    if (!p.standard_error || !(std::abs(p.value) < o.magnitude_sigmas * *p.standard_error)) return "";
    within += fmt::format("{}{} = {:.4g} ± {:.2g} {}", within.empty() ? "" : ", ", p.name, p.value, *p.standard_error,
                          p.unit);
  }
  if (within.empty()) return "";
  return fmt::format("its size is not resolved: {} (within {:g} standard errors of 0, where the effect vanishes)",
                     within, o.magnitude_sigmas);
}

void fill_statistics(const ModelEvaluation& cur, CandidateResult* c, const DiagnoseOptions& o) {
  const ModelEvaluation& m = c->model;
  c->delta_bic = m.bic - cur.bic;
  c->added_parameters = m.parameters - cur.parameters;
  const double lr = cur.chi2 - m.chi2;
  c->lr_statistic = lr;
  if (c->added_parameters > 0 && lr > 0) {
    c->lr_p_value = boost::math::gamma_q(0.5 * c->added_parameters, 0.5 * lr);
    const int dof = m.residuals - m.parameters;
    if (dof > 0 && m.chi2 > 0) {
      c->f_statistic = (lr / c->added_parameters) / (m.chi2 / dof);
      const boost::math::fisher_f dist(c->added_parameters, dof);
      c->f_p_value = boost::math::cdf(boost::math::complement(dist, c->f_statistic));
    }
  }
  c->validation_gain = cur.validation_mean_square - m.validation_mean_square;
  const double excess = std::max(cur.validation_mean_square - 1.0, o.min_gain);
  c->gap_closed = c->validation_gain / excess;
  if (!m.success) {
    c->significant = false;
    c->reason = "the refit failed: " + m.message;
  } else if (!(c->delta_bic < -o.bic_threshold)) {
    c->reason = fmt::format("dBIC = {:+.1f} does not beat the threshold -{:.0f}", c->delta_bic, o.bic_threshold);
  } else if (!(c->validation_gain > o.min_gain)) {
    c->reason = fmt::format("validation gain {:.3g} sigma^2 is within the noise ({:.3g})", c->validation_gain, o.min_gain);
  } else if (!(c->gap_closed > o.min_gap_closed)) {
    c->reason = fmt::format("closes only {:.0f} % of the validation gap", 100 * c->gap_closed);
  } else if (const std::string unresolved = unresolved_magnitude(*c, o); !unresolved.empty()) {
    c->reason = unresolved;
  } else {
    c->significant = true;
    c->reason = fmt::format("dBIC = {:+.1f}, validation gain {:.3g} sigma^2 ({:.0f} % of the gap)", c->delta_bic,
                            c->validation_gain, 100 * c->gap_closed);
  }
}

/// A fitted delay of about half a sample on a command read as linear is the signature of a held
/// (zero-order-hold) command fitted as linear: linear interpolation leads the staircase by Ts/2.
std::string half_sample_delay_note(const CandidateResult& delay, const system_fit::SystemFitSetup& setup) {
  const EffectParameter* d = nullptr;
  for (const auto& p : delay.parameters)
    if (p.name.size() >= 6 && p.name.compare(p.name.size() - 6, 6, ".delay") == 0) d = &p;
  if (d == nullptr) return "";
  for (const Experiment& e : setup.estimation) {
    if (e.find("u") == nullptr || e.hold_of("u") != InputHold::linear || !(e.sample_period > 0.0)) continue;
    const double half = 0.5 * e.sample_period;
    if (std::abs(d->value - half) > 0.3 * half) continue;
    return fmt::format("{} = {:.3g} ms is about half the sample period of {} (Ts/2 = {:.3g} ms), where the command u "
                       "is read as linear: half a sample of delay is what a command held by its controller "
                       "(zero-order hold) looks like when it is fitted as linear. If the recorder held u, declare "
                       "it (sidecar or experiment \"hold\": {{\"u\": \"zero_order\"}}) instead of adding a delay",
                       d->name, d->value * 1e3, e.path, half * 1e3);
  }
  return "";
}

/// The verdict (diagnose.h step 6) and the lines that say why.
void decide_verdict(const DiagnoseOptions& o, DiagnosisResult* r) {
  const ModelEvaluation& base = r->rounds.empty() ? r->final_model : r->rounds.front().current;
  const double ms = r->final_model.validation_mean_square;
  const bool at_floor = ms <= o.noise_floor_factor;
  const double gap = base.validation_mean_square - 1.0;
  const double closed = gap > 0.0 ? (base.validation_mean_square - ms) / gap : 1.0;
  r->verdict_details.push_back(fmt::format(
      "validation mean square {:.3g} sigma^2 (baseline {:.3g}; noise floor 1, at the floor up to {:.3g})", ms,
      base.validation_mean_square, o.noise_floor_factor));
  std::string names;
  for (Effect e : r->accepted) names += (names.empty() ? "" : ", ") + std::string(effect_name(e));
  if (!r->accepted.empty() && (at_floor || closed > o.missing_gap_share)) {
    r->verdict_kind = Verdict::missing;
    r->verdict = "missing: " + names;
    r->verdict_details.push_back(fmt::format("{} close {:.0f} % of the validation gap{}", names, 100.0 * closed,
                                             at_floor ? "" : "; the rest is above the noise floor"));
    return;
  }
  if (r->accepted.empty() && at_floor) {
    r->verdict_kind = Verdict::no_significant_discrepancy;
    r->verdict = "no significant discrepancy";
    return;
  }
  r->verdict_kind = Verdict::unexplained_discrepancy;
  r->verdict = "unexplained discrepancy";
  if (!r->accepted.empty())
    r->verdict_details.push_back(fmt::format("{} accepted but close only {:.0f} % of the validation gap (needed: {:.0f} %)",
                                             names, 100.0 * closed, 100.0 * o.missing_gap_share));
  if (r->rounds.empty()) return;
  // What the residual of the last round's model shows: its strongest findings (signal, against
  // which quantity, frequency where the finding is spectral).
  const Round& last = r->rounds.back();
  int shown = 0;
  for (const Finding& f : last.findings) {
    if (shown == 3) break;
    if (f.text.empty()) continue;
    r->verdict_details.push_back(fmt::format("residual: {} (score {:.1f}{}{})", f.text, f.score,
                                             f.x_label.empty() ? "" : ", against ", f.x_label));
    ++shown;
  }
  for (std::size_t k = 0; k < last.candidates.size() && k < 3; ++k) {
    const CandidateResult& c = last.candidates[k];
    r->verdict_details.push_back(fmt::format("best candidate {}: {} falls short: {}", k + 1, effect_name(c.effect),
                                             c.reason));
  }
}

DiagnosisResult diagnose_system(const system_fit::SystemFitEntry& fits, const system_fit::SystemFitSetup& setup,
                                const DiagnoseOptions& options) {
  const auto t0 = Clock::now();
  const SystemDeclaration& d = fits.declaration();
  const Evaluator evaluator{setup};
  DiagnosisResult result;
  result.system = d.name;
  auto log = [&](const std::string& line) {
    if (options.progress) *options.progress << line << std::endl;
  };

  // Baseline.
  std::vector<DiagnosticData> diag;
  const system_fit::SystemFitOutcome base = fits.fit(setup);
  if (!base.result.success) throw RunFailure("baseline fit failed: " + base.result.message);
  ModelEvaluation current = evaluator.evaluate(base, setup.options.effects, &diag);
  system_fit::SystemFitSetup current_setup = setup;
  // Candidates are fitted by the baseline's method: their chi^2 is compared with the baseline's, and
  // a multiple-shooting cost (segment starts free, continuity residuals) is not a single-shooting
  // one. (An automatic choice at a candidate's start could differ: an overlap or a mount at its
  // nominal value changes the start's modes, and actuator candidates ended in 2-segment fits whose
  // chi^2 was 1e6 above the baseline's.) The segmented fit of a resonance is fit_candidate's own.
  if (current_setup.options.method == system_fit::Method::kAutomatic)
    current_setup.options.method = base.report.method;
  if (current_setup.options.method == system_fit::Method::kMultipleShooting && !(current_setup.options.segment_duration > 0.0))
    current_setup.options.segment_duration = base.report.segment_duration;
  log(fmt::format("baseline fitted in {:.1f} s ({}): validation fit {:.1f} %, mean square {:.3g} sigma^2", current.seconds,
                  current.fit_cost, current.mean_fit_percent(), current.validation_mean_square));

  if (const double coarse = coarse_duration(current_setup, options); coarse > 0.0)
    log(fmt::format("candidates are fitted on the leading {:.3g} s of each record first, then polished on the whole "
                    "{:.3g} s",
                    coarse, longest_record(current_setup)));

  std::vector<Effect> library = options.candidates;
  if (library.empty())
    for (const auto& e : d.effects) library.push_back(e.effect);

  for (int round = 0; round <= options.max_accepted; ++round) {
    Round r;
    r.current = current;
    for (const auto& dd : diag) {
      std::vector<Finding> f = run_diagnostics(dd);
      for (auto& x : f) {
        x.name = x.name + " [" + dd.experiment + "]";
        r.findings.push_back(std::move(x));
      }
    }
    std::stable_sort(r.findings.begin(), r.findings.end(),
                     [](const Finding& a, const Finding& b) { return a.score > b.score; });
    r.effect_scores = effect_scores(r.findings);
    std::map<std::string, double> starts;
    for (const auto& f : r.findings)
      for (const auto& [name, v] : f.starts)
        if (!starts.count(name)) starts[name] = v;
    // A resonance in the residuals when it is the strongest finding (findings are sorted by score):
    // only then do the resonance-shifting candidates get the (costly) segmented second fit.
    double resonance_frequency = 0.0;
    if (!r.findings.empty() && r.findings.front().score > kResonanceScore &&
        r.findings.front().numbers.contains("peak_frequency"))
      resonance_frequency = r.findings.front().numbers["peak_frequency"].get<double>();

    std::vector<Effect> todo;
    for (Effect e : library)
      if (d.supports(e) && !current.effects.has(e)) todo.push_back(e);
    if (todo.empty()) {
      result.rounds.push_back(std::move(r));
      break;
    }
    // Diagnostics order the work (strongest evidence first); every candidate runs.
    std::stable_sort(todo.begin(), todo.end(), [&](Effect a, Effect b) {
      return (r.effect_scores.count(a) ? r.effect_scores.at(a) : 0.0) > (r.effect_scores.count(b) ? r.effect_scores.at(b) : 0.0);
    });
    // The current model on the coarse stage's leading part (its estimate, no iterations).
    CoarseReference coarse_reference;
    if (const double coarse = coarse_duration(current_setup, options); coarse > 0.0) {
      ModelEvaluation at_estimate = current;
      system_fit::SystemFitSetup part = leading_part(
          extended_setup(d, current_setup, at_estimate, std::nullopt, {}, options.candidate_settings), coarse);
      part.solver.max_iterations = 0;
      const system_fit::SystemFitOutcome ref = fits.fit(part);
      if (ref.result.success)
        coarse_reference = {coarse, 2.0 * ref.result.cost, ref.result.residuals, ref.result.free_count, current.chi2,
                            current.residuals};
    }
    std::vector<CandidateResult> cands(todo.size());
    std::vector<std::vector<DiagnosticData>> cand_diag(todo.size());
    std::vector<std::string> progress_lines(todo.size());
    std::mutex log_mutex;
    // One refit of a candidate from `effect_starts`: its model, parameters and statistics in *c, its
    // diagnostics' data in *c_diag, the setup it used in *used.
    auto attempt = [&](const std::map<std::string, double>& effect_starts, CandidateResult* c,
                       std::vector<DiagnosticData>* c_diag, system_fit::SystemFitSetup* used) {
      c->parameters.clear();
      c_diag->clear();
      try {
        *used = extended_setup(d, current_setup, current, c->effect, effect_starts, options.candidate_settings);
        // Restarts too (a resonance-shifting candidate needs the segmented fit from any start).
        const system_fit::SystemFitOutcome out =
            fit_coarse_to_fine(fits, d, c->effect, resonance_frequency, options, coarse_reference, used, &c->fit_stage);
        EffectSet on = current.effects;
        on.set(c->effect);
        c->model = evaluator.evaluate(out, on, c_diag);
        for (const auto& name : d.effect_info(c->effect)->parameters) {
          EffectParameter p;
          p.name = name;
          p.unit = d.parameters[d.parameter_index(name)].unit;
          for (const auto& spec : used->parameters)
            if (spec.name == name && spec.start) p.start = *spec.start;
          p.value = c->model.value(name);
          p.standard_error = c->model.error(name);
          p.vanishes_at_zero = d.parameters[d.parameter_index(name)].lower == 0.0;
          c->parameters.push_back(p);
        }
      } catch (const std::exception& ex) {
        c->model = ModelEvaluation{};
        c->model.success = false;
        c->model.message = ex.what();
      }
      fill_statistics(current, c, options);
    };
    // A refit that ends with less likelihood than the model it extends (started at its estimate)
    // stopped short of its optimum: the extension contains the current model.
    auto converged = [&](const CandidateResult& c) {
      return c.model.success &&
             c.model.chi2 <= current.chi2 + std::max(options.restart_chi2, options.restart_share * current.chi2);
    };
    auto refit_candidate = [&](std::size_t i) {
      CandidateResult& c = cands[i];
      c.effect = todo[i];
      c.diagnostic_score = r.effect_scores.count(c.effect) ? r.effect_scores.at(c.effect) : 0.0;
      const auto tc = Clock::now();
      // A configured start takes precedence over the diagnostics' one.
      std::map<std::string, double> first = starts;
      if (const auto ce = options.candidate_settings.find(c.effect); ce != options.candidate_settings.end())
        for (const auto& [name, search] : ce->second)
          if (search.start) first.erase(name);
      system_fit::SystemFitSetup cs;
      attempt(first, &c, &cand_diag[i], &cs);
      c.first_delta_bic = c.delta_bic;
      if (!converged(c)) {
        // Restarts: the diagnostics' starts (when they differ from the first), then a short
        // multistart of the effect parameters over their search range, until one converges; the
        // lowest chi^2 is kept.
        const std::vector<std::string>& own = d.effect_info(c.effect)->parameters;
        std::vector<std::pair<std::string, std::map<std::string, double>>> plan;
        std::map<std::string, double> from_diagnostics;
        for (const auto& name : own)
          if (starts.count(name) && !first.count(name)) from_diagnostics[name] = starts.at(name);
        if (!from_diagnostics.empty()) plan.emplace_back("diagnostics' start", from_diagnostics);
        for (int k = 0; k < options.multistart_points; ++k)
          plan.emplace_back(fmt::format("multistart {}/{}", k + 1, options.multistart_points),
                            multistart_point(cs, own, (k + 0.5) / options.multistart_points));
        // Tried in the order of their cost at the start (a fit of no iterations: the cost and one
        // Jacobian at the start, not a solve), lowest first, so that the start nearest a minimum is refitted before the
        // others (the actuator's mount on records without compliance: the stiffest of the three
        // multistart points converged, the other two ended at dBIC +5e3 for 15 s each).
        std::vector<double> start_cost(plan.size(), std::numeric_limits<double>::infinity());
        for (std::size_t k = 0; k < plan.size(); ++k) {
          try {
            system_fit::SystemFitSetup at_start =
                extended_setup(d, current_setup, current, c.effect, plan[k].second, options.candidate_settings);
            at_start.solver.max_iterations = 0;
            if (const auto out = fits.fit(at_start); out.result.success) start_cost[k] = out.result.cost;
          } catch (const std::exception&) {
            // An unevaluable start goes last.
          }
        }
        std::vector<std::size_t> order(plan.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return start_cost[a] < start_cost[b]; });
        std::vector<std::pair<std::string, std::map<std::string, double>>> ordered;
        for (std::size_t k : order) ordered.push_back(std::move(plan[k]));
        plan = std::move(ordered);
        for (const auto& [from, restart_starts] : plan) {
          CandidateResult t;
          t.effect = c.effect;
          t.diagnostic_score = c.diagnostic_score;
          std::vector<DiagnosticData> t_diag;
          system_fit::SystemFitSetup t_setup;
          attempt(restart_starts, &t, &t_diag, &t_setup);
          c.restarts.push_back({from, restart_starts, t.model.success, t.delta_bic});
          if (t.model.success && (!c.model.success || t.model.chi2 < c.model.chi2)) {
            t.first_delta_bic = c.first_delta_bic;
            t.restarts = std::move(c.restarts);
            c = std::move(t);
            cand_diag[i] = std::move(t_diag);
            cs = std::move(t_setup);
          }
          if (converged(c)) break;  // a short multistart: until one converges
        }
      }
      if (c.significant) {
        if (const std::string why = compensation(d, c, cs); !why.empty()) {
          c.significant = false;
          c.compensating = true;
          c.reason = "compensating: " + why + " (otherwise significant: " + c.reason + ")";
        }
      }
      progress_lines[i] = fmt::format(
          "  round {}: {} ({:.1f} s; {}last fit {}): dBIC {:+.1f}, validation MS {:.3g} -> {:.3g}{}{}", round + 1,
          effect_name(c.effect), seconds_since(tc), c.fit_stage.empty() ? std::string() : c.fit_stage + "; ",
          c.model.fit_cost, c.delta_bic, current.validation_mean_square, c.model.validation_mean_square,
          c.significant ? " significant" : "",
          c.restarts.empty() ? std::string()
                             : fmt::format(" ({} restarts; first refit dBIC {:+.3g})", c.restarts.size(),
                                           c.first_delta_bic));
      std::lock_guard<std::mutex> lock(log_mutex);
      log(progress_lines[i]);
    };
    // The refits, here or in other processes (options.task_runner); a refit run elsewhere comes
    // back whole (its result, its residual data, its progress line), so the ranking below sees the
    // same candidates whichever process ran them.
    SharedTasks refits;
    refits.count = todo.size();
    refits.threads = options.threads;
    refits.run = refit_candidate;
    refits.encode = [&](std::size_t i) { return encode_candidate({cands[i], cand_diag[i], progress_lines[i]}); };
    refits.decode = [&](std::size_t i, const std::string& bytes) {
      CandidateOutcome outcome = decode_candidate(bytes);
      cands[i] = std::move(outcome.result);
      cand_diag[i] = std::move(outcome.diagnostics);
      progress_lines[i] = std::move(outcome.progress_line);
      log(progress_lines[i]);
    };
    run_tasks(options.task_runner, refits);

    std::vector<std::size_t> order(cands.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (cands[a].significant != cands[b].significant) return cands[a].significant;
      if (cands[a].model.success != cands[b].model.success) return cands[a].model.success;
      return cands[a].delta_bic < cands[b].delta_bic;
    });
    for (std::size_t i : order) r.candidates.push_back(cands[i]);
    const CandidateResult* top = r.candidates.empty() ? nullptr : &r.candidates.front();
    if (top && top->significant) {
      for (std::size_t k = 1; k < r.candidates.size(); ++k) {
        const CandidateResult& c = r.candidates[k];
        if (!c.significant) continue;
        const bool bic_close = std::abs(c.delta_bic - top->delta_bic) < options.indistinguishable_bic;
        const bool gain_close = std::abs(c.validation_gain - top->validation_gain) <
                                options.indistinguishable_gain * std::abs(top->validation_gain);
        if (bic_close || gain_close)
          r.ambiguities.push_back(fmt::format("{} and {} cannot be told apart by these data ({}); {}",
                                              effect_name(top->effect), effect_name(c.effect),
                                              bic_close ? fmt::format("dBIC differ by {:.1f}", std::abs(c.delta_bic - top->delta_bic))
                                                        : "nearly equal validation gain",
                                              separating_experiment(top->effect, c.effect)));
      }
      r.accepted = top->effect;
      if (top->effect == Effect::transport_delay) {
        if (std::string note = half_sample_delay_note(*top, setup); !note.empty()) r.notes.push_back(std::move(note));
      }
      result.accepted.push_back(top->effect);
      // The accepted model becomes the current one.
      const std::size_t idx = order.front();
      current = cands[idx].model;
      diag = std::move(cand_diag[idx]);
      std::map<std::string, double> none;
      ModelEvaluation for_setup = current;
      for_setup.effects.set(top->effect, false);  // extended_setup adds it back with its parameters free
      current_setup = extended_setup(d, current_setup, for_setup, top->effect, none, options.candidate_settings);
      log(fmt::format("round {}: accepted {}", round + 1, effect_name(top->effect)));
      result.rounds.push_back(std::move(r));
      if (static_cast<int>(result.accepted.size()) >= options.max_accepted) break;
    } else {
      result.rounds.push_back(std::move(r));
      break;
    }
  }
  // Backward check (stepwise selection): an effect accepted early can stand in for one accepted
  // later (a delay mimicking leakage before leakage is in). Each accepted effect must still pass
  // the acceptance test when it is the one added last; the first that does not is dropped and
  // the check repeats.
  for (bool again = result.accepted.size() >= 2; again && result.accepted.size() >= 2;) {
    again = false;
    for (std::size_t k = 0; k < result.accepted.size(); ++k) {
      const Effect e = result.accepted[k];
      system_fit::SystemFitSetup reduced = current_setup;
      reduced.options.effects.set(e, false);
      const std::vector<std::string>& own = d.effect_info(e)->parameters;
      reduced.parameters.erase(std::remove_if(reduced.parameters.begin(), reduced.parameters.end(),
                                              [&](const fit::ParameterSpec& p) {
                                                return std::find(own.begin(), own.end(), p.name) != own.end();
                                              }),
                               reduced.parameters.end());
      system_fit::SystemFitOutcome out;
      try {
        out = fits.fit(reduced);
      } catch (const std::exception& ex) {
        log(fmt::format("backward check: refit without {} failed: {}", effect_name(e), ex.what()));
        continue;
      }
      if (!out.result.success) continue;
      EffectSet on = current.effects;
      on.set(e, false);
      const ModelEvaluation without = evaluator.evaluate(out, on, nullptr);
      CandidateResult back;
      back.effect = e;
      back.model = current;
      fill_statistics(without, &back, options);
      log(fmt::format("backward check: {} added last: dBIC {:+.1f}, validation MS {:.3g} -> {:.3g}{}", effect_name(e),
                      back.delta_bic, without.validation_mean_square, current.validation_mean_square,
                      back.significant ? " (kept)" : " (dropped)"));
      if (back.significant) continue;
      result.dropped.push_back(e);
      result.dropped_reasons.push_back(fmt::format("{}: not significant once the others are in ({})", effect_name(e),
                                                   back.reason));
      result.accepted.erase(result.accepted.begin() + static_cast<std::ptrdiff_t>(k));
      current = without;
      current_setup = reduced;
      again = true;
      break;
    }
  }
  result.final_model = current;
  decide_verdict(options, &result);
  result.wall_seconds = seconds_since(t0);
  return result;
}

std::string fmt_value(double v, const std::string& unit) { return fmt::format("{:.4g} {}", v, unit); }


}  // namespace

std::string candidate_line(const CandidateResult& c) {
  std::string params;
  for (const auto& p : c.parameters) {
    if (!params.empty()) params += ", ";
    params += p.name + " = " + fmt_value(p.value, p.unit);
    if (p.standard_error) params += fmt::format(" ± {:.2g}", *p.standard_error);
  }
  return params;
}

DiagnosisResult diagnose(const system_fit::SystemFitSetup& setup, const DiagnoseOptions& options) {
  if (const std::string bad = options.Validate(); !bad.empty()) throw InputError("diagnose options: " + bad);
  if (setup.validation.empty())
    throw setup.locator.file().empty()
        ? InputError("hydroid diagnose needs at least one validation experiment")
        : setup.locator.error("", "hydroid diagnose needs at least one validation experiment (\"validation\": [...])");
  if (const system_fit::SystemFitEntry* fits = system_fit::find_system_fit(setup.options.system))
    return diagnose_system(*fits, setup, options);
  const std::string msg = "hydroid diagnose supports the fitted systems (" + system_fit::registered_system_fit_names() +
                          "), not '" + setup.options.system + "'";
  if (setup.locator.file().empty()) throw InputError(msg);
  throw setup.locator.error("/options/system", msg);
}

CandidateSettings candidate_settings_from_config(const nlohmann::json& config, const std::string& system,
                                                 const JsonDocument& locator) {
  if (!config.is_object() || !config.contains("diagnose")) return {};
  const nlohmann::json& block = config["diagnose"];
  if (const system_fit::SystemFitEntry* fits = system_fit::find_system_fit(system))
    return read_candidate_settings(block, fits->declaration(), locator);
  return {};  // diagnose() names the unsupported system
}

std::string format_summary(const DiagnosisResult& r) {
  std::ostringstream s;
  const ModelEvaluation& base = r.rounds.empty() ? r.final_model : r.rounds.front().current;
  s << fmt::format("hydroid diagnose ({}): baseline effects [{}]\n", r.system,
                   [&] {
                     std::string out;
                     for (const auto& n : base.effects.names()) out += (out.empty() ? "" : ", ") + n;
                     return out.empty() ? std::string("none") : out;
                   }());
  s << "baseline validation:";
  for (const auto& m : base.validation)
    s << (m.without_variance
              ? fmt::format(" {} no variance beyond its noise (NRMSE {:.3g}, noise floor {:.3g})", m.signal, m.nrmse,
                            m.noise_nrmse)
              : fmt::format(" {} fit {:.1f} % (NRMSE {:.3g}, noise floor {:.3g})", m.signal, m.fit_percent, m.nrmse,
                            m.noise_nrmse));
  s << "\n";
  for (std::size_t k = 0; k < r.rounds.size(); ++k) {
    const Round& round = r.rounds[k];
    if (round.accepted) {
      const CandidateResult& c = round.candidates.front();
      // The finding that points most to the accepted effect.
      const Finding* why = nullptr;
      double best = -1;
      for (const auto& f : round.findings) {
        auto it = f.points_to.find(c.effect);
        if (it != f.points_to.end() && it->second > best) {
          best = it->second;
          why = &f;
        }
      }
      s << fmt::format("round {}: {}{} -> {}: {}; validation fit {:.1f} % -> {:.1f} %; dBIC = {:+.0f} (LR p = {:.2g})\n", k + 1,
                       why ? why->text : "", why ? "" : "(no diagnostic pointed to it)", effect_name(c.effect),
                       candidate_line(c), round.current.mean_fit_percent(), c.model.mean_fit_percent(), c.delta_bic,
                       c.lr_p_value);
      for (const auto& a : round.ambiguities) s << "  note: " << a << "\n";
      for (const auto& n : round.notes) s << "  note: " << n << "\n";
    } else {
      s << fmt::format("round {}: no candidate beats the noise", k + 1);
      if (!round.candidates.empty()) {
        const CandidateResult& c = round.candidates.front();
        s << fmt::format(" (best {}: {})", effect_name(c.effect), c.reason);
      }
      s << "\n";
    }
    s << "  ranked:";
    for (std::size_t q = 0; q < round.candidates.size() && q < 4; ++q)
      s << fmt::format(" {}{} dBIC {:+.0f};", effect_name(round.candidates[q].effect),
                       round.candidates[q].significant ? "*" : "", round.candidates[q].delta_bic);
    s << "\n";
  }
  for (const auto& reason : r.dropped_reasons) s << "dropped by the backward check: " << reason << "\n";
  for (const auto& round : r.rounds)
    for (const auto& c : round.candidates) {
      if (c.restarts.empty()) continue;
      s << fmt::format("restarted {} (first refit dBIC {:+.3g}: not converged):", effect_name(c.effect), c.first_delta_bic);
      for (const auto& x : c.restarts)
        s << fmt::format(" {} {};", x.from, x.success ? fmt::format("dBIC {:+.3g}", x.delta_bic) : std::string("failed"));
      s << fmt::format(" kept dBIC {:+.3g}\n", c.delta_bic);
    }
  for (const auto& round : r.rounds)
    for (const auto& c : round.candidates)
      if (c.compensating) s << "compensating (not accepted): " << effect_name(c.effect) << ": " << c.reason << "\n";
  for (const auto& m : r.final_model.validation)
    if (m.without_variance)
      s << fmt::format("note: {} in {} has no variance beyond its noise; its fit % is left out of the means\n", m.signal,
                       m.experiment);
  s << "verdict: " << r.verdict;
  if (!r.accepted.empty())
    s << fmt::format("; extended model validation fit {:.1f} % (NRMSE {:.3g} -> {:.3g}, noise floor {:.3g})",
                     r.final_model.mean_fit_percent(), base.mean_nrmse(), r.final_model.mean_nrmse(),
                     r.final_model.mean_noise_nrmse());
  s << fmt::format(" [{:.1f} s]\n", r.wall_seconds);
  for (const auto& line : r.verdict_details) s << "  " << line << "\n";
  return s.str();
}

namespace {
nlohmann::ordered_json metrics_json(const ModelEvaluation& m) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json eff = nlohmann::ordered_json::array();
  for (const auto& n : m.effects.names()) eff.push_back(n);
  j["effects"] = eff;
  j["success"] = m.success;
  j["chi2"] = m.chi2;
  j["residuals"] = m.residuals;
  j["free_parameters"] = m.parameters;
  j["bic"] = m.bic;
  j["validation_mean_square"] = m.validation_mean_square;
  j["validation_fit_percent"] = m.mean_fit_percent();
  nlohmann::ordered_json sig = nlohmann::ordered_json::array();
  for (const auto& q : m.validation)
    sig.push_back({{"experiment", q.experiment}, {"signal", q.signal}, {"nrmse", q.nrmse}, {"fit_percent", q.fit_percent},
                   {"noise_nrmse", q.noise_nrmse}, {"mean_square", q.mean_square},
                   {"without_variance", q.without_variance}});
  j["validation"] = sig;
  nlohmann::ordered_json par = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < m.free.size(); ++i) {
    nlohmann::ordered_json p;
    p["value"] = m.value(m.free[i]);
    if (i < m.standard_error.size() && m.standard_error[i]) p["standard_error"] = *m.standard_error[i];
    par[m.free[i]] = p;
  }
  j["free"] = par;
  return j;
}
}  // namespace

nlohmann::ordered_json to_json(const DiagnosisResult& r) {
  nlohmann::ordered_json j;
  j["system"] = r.system;
  j["verdict"] = r.verdict;
  j["verdict_kind"] = r.verdict_kind == Verdict::missing                      ? "missing"
                      : r.verdict_kind == Verdict::unexplained_discrepancy    ? "unexplained_discrepancy"
                                                                              : "no_significant_discrepancy";
  j["verdict_details"] = r.verdict_details;
  nlohmann::ordered_json acc = nlohmann::ordered_json::array();
  for (Effect e : r.accepted) acc.push_back(effect_name(e));
  j["accepted"] = acc;
  nlohmann::ordered_json dropped = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < r.dropped.size(); ++k)
    dropped.push_back({{"effect", effect_name(r.dropped[k])}, {"reason", r.dropped_reasons[k]}});
  j["dropped"] = dropped;
  j["baseline"] = metrics_json(r.rounds.empty() ? r.final_model : r.rounds.front().current);
  j["final"] = metrics_json(r.final_model);
  nlohmann::ordered_json rounds = nlohmann::ordered_json::array();
  for (const auto& round : r.rounds) {
    nlohmann::ordered_json jr;
    nlohmann::ordered_json f = nlohmann::ordered_json::array();
    for (const auto& x : round.findings) f.push_back(to_json(x));
    jr["diagnostics"] = f;
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < round.candidates.size(); ++k) {
      const CandidateResult& x = round.candidates[k];
      nlohmann::ordered_json jc;
      jc["rank"] = k + 1;
      jc["effect"] = effect_name(x.effect);
      jc["diagnostic_score"] = x.diagnostic_score;
      jc["significant"] = x.significant;
      jc["compensating"] = x.compensating;
      jc["reason"] = x.reason;
      nlohmann::ordered_json ps = nlohmann::ordered_json::array();
      for (const auto& p : x.parameters) {
        nlohmann::ordered_json jp{{"name", p.name}, {"unit", p.unit}, {"start", p.start}, {"value", p.value}};
        if (p.standard_error) jp["standard_error"] = *p.standard_error;
        ps.push_back(jp);
      }
      jc["parameters"] = ps;
      jc["delta_bic"] = x.delta_bic;
      jc["added_parameters"] = x.added_parameters;
      jc["likelihood_ratio"] = {{"statistic", x.lr_statistic}, {"p_value", x.lr_p_value}};
      jc["f_test"] = {{"statistic", x.f_statistic}, {"p_value", x.f_p_value}};
      jc["validation_gain"] = x.validation_gain;
      jc["gap_closed"] = x.gap_closed;
      jc["fit_seconds"] = x.model.seconds;
      if (!x.restarts.empty()) {
        nlohmann::ordered_json rs = nlohmann::ordered_json::array();
        for (const auto& q : x.restarts)
          rs.push_back({{"from", q.from}, {"starts", q.starts}, {"success", q.success}, {"delta_bic", q.delta_bic}});
        jc["first_delta_bic"] = x.first_delta_bic;
        jc["restarts"] = rs;
      }
      jc["model"] = metrics_json(x.model);
      if (!x.model.success) jc["message"] = x.model.message;
      c.push_back(jc);
    }
    jr["candidates"] = c;
    jr["ambiguities"] = round.ambiguities;
    jr["notes"] = round.notes;
    jr["accepted"] = round.accepted ? nlohmann::ordered_json(effect_name(*round.accepted)) : nlohmann::ordered_json();
    rounds.push_back(jr);
  }
  j["rounds"] = rounds;
  j["wall_seconds"] = r.wall_seconds;
  return j;
}

}  // namespace hydroid::diagnosis
