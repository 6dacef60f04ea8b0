#pragma once
// `hydroid diagnose`: what the simulation gets wrong, which physical effect is missing, and what
// adding it gains -- measured on validation data.
//
//   1. fit the baseline (a whole-system fit configuration, ident/system_fit/system_fit.h); residuals
//      e = measured - simulated per signal on estimation and validation data;
//   2. residual diagnostics (diagnostics.h) score the effects each residual signature points to;
//   3. every candidate effect the system supports and the current model lacks is switched on and
//      refitted (its own parameters free, plus the baseline's free ones started at their estimate;
//      starts suggested by the diagnostics where they can), on a pool of `threads` workers. The
//      diagnostics only order the work; no candidate is skipped;
//   4. each candidate is measured against the current model:
//        BIC = chi^2 + k ln m            chi^2 = sum of squared noise-normalised estimation residuals
//                                        (Gaussian likelihood with the stated sensor sigmas), k free
//                                        parameters, m residuals; dBIC = BIC_candidate - BIC_current;
//        LR  = chi^2_current - chi^2_candidate ~ chi^2(dk)  (nested models, known sigma) and the
//              F test F = (dchi^2 / dk) / (chi^2_candidate / (m - k)) (sigma unknown);
//        validation mean square MS = mean of squared normalised validation residuals (noise floor =
//              1), gain = MS_current - MS_candidate, gap closed = gain / (MS_current - 1); per signal
//              NRMSE and fit % before/after, and the noise-floor NRMSE sigma / range(y);
//      a candidate is SIGNIFICANT when dBIC < -bic_threshold, gain > min_gain (sigma^2 units) and
//      gap closed > min_gap_closed. Candidates are ranked by dBIC (significant first);
//      two candidates whose dBIC differ by less than indistinguishable_bic, or whose validation
//      gains are within indistinguishable_gain of each other, are reported as not separable by these
//      data, with the experiment that would separate them;
//      a candidate whose refit ends with chi^2 above the current model's by more than
//      max(restart_chi2, restart_share chi^2_current) has not converged (a nested extension started at the current estimate cannot
//      lose likelihood at its optimum): it is restarted from the diagnostics' start values and a
//      short multistart of its effect parameters within their bounds before it is ranked;
//      a significant candidate with an effect parameter on its search bound (other than a lower
//      bound of 0, where the effect vanishes) or outside its table's physical range is COMPENSATING
//      other model-form error: reported, never accepted;
//   5. the best significant candidate is accepted and the search repeats from the extended model
//      until no candidate is significant or max_accepted effects were added;
//   6. the verdict (three, see Verdict): "no significant discrepancy" only at the noise floor,
//      "missing: X" when the accepted effects close most of the validation gap, otherwise
//      "unexplained discrepancy" with what the residual shows and why the best candidates fall short.
//
// Supported systems: boom and actuator (models/systems/).

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ident/core/task_runner.h"
#include "ident/diagnosis/candidate_settings.h"
#include "ident/diagnosis/diagnostics.h"
#include "ident/params/parameter_set.h"
#include "ident/system_fit/system_fit.h"

namespace hydroid::diagnosis {

struct DiagnoseOptions {
  int threads = 2;                        ///< candidate refits in parallel (>= 1)
  int max_accepted = 3;                   ///< effects added at most
  double bic_threshold = 10.0;            ///< significant: dBIC < -bic_threshold
  double min_gain = 0.05;                 ///< significant: validation MS gain > this [sigma^2]
  double min_gap_closed = 0.1;            ///< significant: gain > this share of (MS_current - 1)
  /// Significant also needs the effect's size resolved: not every parameter at which it vanishes
  /// (value 0) lies within this many standard errors of 0. The likelihood ratio and the Wald test
  /// disagree there (a 128 +- 72 N static friction bump in a closed-loop control record without
  /// friction dropped chi^2 by 730: a shape near v = 0 that fits other model error, not friction).
  double magnitude_sigmas = 2.0;
  double indistinguishable_bic = 10.0;    ///< |dBIC_a - dBIC_b| below: not separable
  double indistinguishable_gain = 0.05;   ///< relative difference of validation gains below: not separable
  /// Restart a candidate whose refit ends with chi^2 above the current model's chi^2_c by more
  /// than max(restart_chi2, restart_share chi^2_c): far worse than the model it extends and
  /// started from, i.e. not converged (the overlap refits of issue 14 ended at dBIC +1e6..+1e8). A
  /// smaller loss is ranked as it is: restarting it would cost more than it can change (the
  /// actuator's mount_compliance, +2.5e3 on chi^2_c 2.5e4, took 100 s in three restarts that all
  /// ended higher).
  double restart_chi2 = 10.0;
  double restart_share = 0.5;
  int multistart_points = 3;              ///< multistart starts of a restarted candidate's effect parameters
  /// Coarse to fine on long records: every candidate refit (restarts too) runs first on the leading
  /// max(coarse_minimum, coarse_share x record) seconds of each estimation record, then is polished
  /// on the whole records from that estimate (a handful of iterations instead of tens at the full
  /// cost). Records shorter than twice that are fitted whole; coarse_share = 0 turns it off.
  double coarse_share = 0.25;
  double coarse_minimum = 2.0;            ///< [s]
  /// The polish on the whole records first runs this many iterations; it goes on to convergence
  /// only if the candidate then beats the current model (dBIC < -bic_threshold). A candidate that
  /// does not, after a coarse fit and these iterations, is not made significant by crawling on (the
  /// actuator's mount compliance without a compliant mount: 35 more iterations at 4 RK4 steps per
  /// sample, ending at dBIC +4e3); its dBIC is then that of the stopped polish, an upper bound.
  int polish_probe_iterations = 5;
  /// A candidate whose coarse fit ends with more chi^2 than the current model on the leading part
  /// (it contains that model, so its search ended in a worse basin) is evaluated on the whole
  /// records at its coarse estimate instead of polished; false: polished like any other.
  bool skip_polish_after_coarse_loss = true;
  /// A candidate with an effect parameter on its search bound (not a lower bound of 0) after its
  /// coarse fit and still after the probe stops there: the verdict reports it as compensating
  /// whatever a polish to convergence adds; its dBIC is that of the stopped polish, an upper bound.
  /// false: polished to convergence like any other significant candidate.
  bool stop_polish_on_bound = true;
  /// The polish's RK4 step rule looks at a box of +-this around its start (SystemFitOptions::
  /// step_box) instead of the search range's corners, which made friction and compliance
  /// candidates integrate at 4-6 steps per sample; 0 = the search range.
  double polish_step_box = 0.5;
  /// At the noise floor: validation mean square <= this [sigma^2]. Control baselines sit at 0.95
  /// sigma^2 (tests/diagnosis, both systems) and extended fits of found effects at 0.96-1.27 (the
  /// boom's flow effects highest: RK4 on sampled inputs); 1.5 keeps them at the floor, above the
  /// ~0.03 scatter of the mean square of a few thousand samples, while a misfit of half the noise
  /// variance on top counts (issue 14 saw 1.3-2.1 where other simulators' data left a misfit).
  double noise_floor_factor = 1.5;
  /// "missing: X": the accepted effects close more than this share of the baseline's validation gap
  /// (MS_baseline - 1); less is "unexplained discrepancy".
  double missing_gap_share = 0.5;
  /// Effects to try; empty = every effect the system supports.
  std::vector<Effect> candidates;
  /// Configured bounds and start values of candidates' parameters (the "diagnose" block of the
  /// configuration, candidate_settings.h); unlisted parameters: the default search range.
  CandidateSettings candidate_settings;
  /// Progress lines ("round 1: coulomb_friction done (12 s)"); null = silent.
  std::ostream* progress = nullptr;
  /// Where a round's candidate refits run: null = on `threads` threads of this process; apps/
  /// gives one that spreads them over MPI ranks (ident/core/task_runner.h), each rank running the
  /// whole diagnosis and receiving the refits of the others, so every rank ranks the same
  /// candidates. The baseline, the diagnostics, the ranking and the backward check run on each.
  const TaskRunner* task_runner = nullptr;

  std::string Validate() const;
};

/// Validation metrics of one signal.
struct SignalMetrics {
  std::string experiment;
  std::string signal;
  std::string unit;
  double nrmse = 0.0;        ///< RMSE / range(y)
  double fit_percent = 0.0;  ///< 100 (1 - ||e|| / ||y - ybar||)
  double noise_nrmse = 0.0;  ///< sigma / range(y): what a perfect model reaches
  double mean_square = 0.0;  ///< mean (e / sigma)^2 (noise floor 1)
  /// No variance beyond its noise (quality::has_no_variance): fit % not meaningful (NaN), skipped
  /// by the means over signals.
  bool without_variance = false;
};

/// One validation signal's time series under a model.
struct Prediction {
  std::string experiment, signal, unit;
  std::vector<double> t, measured, predicted;
};

/// A fitted model (baseline or candidate) and how it does.
struct ModelEvaluation {
  EffectSet effects;
  bool success = false;
  std::string message;
  std::vector<std::string> free;       ///< free parameter names
  std::vector<double> estimate;        ///< every parameter (fit table order: declared + offsets)
  std::vector<std::string> names;      ///< names of `estimate`
  std::vector<std::optional<double>> standard_error;  ///< of `free`
  double chi2 = 0.0;                   ///< 2 cost, estimation
  int residuals = 0;                   ///< m
  int parameters = 0;                  ///< k (free)
  double bic = 0.0;                    ///< chi2 + k ln m
  double validation_mean_square = 0.0; ///< over every validation signal and sample
  std::vector<SignalMetrics> validation;
  std::vector<Prediction> predictions; ///< validation
  double seconds = 0.0;                ///< fit wall time
  std::string fit_cost;                ///< how the fit spent it: iterations, method, RK4 steps per sample
  std::vector<std::string> warnings;
  std::optional<ParameterSet> parameter_set;  ///< the fit's parameter file

  double value(const std::string& name) const;  ///< NaN if absent
  std::optional<double> error(const std::string& name) const;
  double mean_fit_percent() const;  ///< over the signals with variance
  double mean_nrmse() const;
  double mean_noise_nrmse() const;
};

struct EffectParameter {
  std::string name;
  std::string unit;
  double start = 0.0;
  double value = 0.0;
  std::optional<double> standard_error;
  bool vanishes_at_zero = false;  ///< the effect is absent at value 0 (delay, leakage, friction force)
};

/// One restart of a candidate whose first refit did not converge.
struct Restart {
  std::string from;                       ///< "diagnostics' start" / "multistart 2/3"
  std::map<std::string, double> starts;   ///< effect parameter starts
  bool success = false;
  double delta_bic = 0.0;                 ///< of this restart's fit against the current model
};

struct CandidateResult {
  Effect effect = Effect::transport_delay;
  double diagnostic_score = 0.0;   ///< what the diagnostics said before the refit
  ModelEvaluation model;
  std::vector<EffectParameter> parameters;
  double delta_bic = 0.0;
  int added_parameters = 0;
  double lr_statistic = 0.0, lr_p_value = 1.0;
  double f_statistic = 0.0, f_p_value = 1.0;
  double validation_gain = 0.0;    ///< MS_current - MS_candidate [sigma^2]
  double gap_closed = 0.0;         ///< gain / (MS_current - 1)
  bool significant = false;
  std::string reason;              ///< why (not) significant
  /// Significant, but an effect parameter ended on its search bound or outside its physical range:
  /// the effect stands in for other model error; not accepted. `reason` says which parameter.
  bool compensating = false;
  double first_delta_bic = 0.0;    ///< of the first refit (differs from delta_bic after restarts)
  std::string fit_stage;           ///< its (last) refit's stages: a segmented second fit and why, the coarse stage's dBIC, polish capped or not
  std::vector<Restart> restarts;   ///< empty: the first refit converged
};

enum class Verdict { no_significant_discrepancy, missing, unexplained_discrepancy };

struct Round {
  ModelEvaluation current;                 ///< the model this round starts from
  std::vector<Finding> findings;           ///< diagnostics of its residuals (validation and estimation)
  std::map<Effect, double> effect_scores;
  std::vector<CandidateResult> candidates; ///< ranked
  std::vector<std::string> ambiguities;    ///< "coulomb_friction and stribeck_friction ... a slow ramp ..."
  std::vector<std::string> notes;          ///< what the accepted effect may stand for (half-sample delay ...)
  std::optional<Effect> accepted;
};

struct DiagnosisResult {
  std::string system;
  std::vector<Round> rounds;
  std::vector<Effect> accepted;     ///< in the final model, in the order they were accepted
  /// Accepted in a round, then dropped by the backward check: not significant once the later
  /// effects were in (one line each: effect and the statistic).
  std::vector<Effect> dropped;
  std::vector<std::string> dropped_reasons;
  Verdict verdict_kind = Verdict::no_significant_discrepancy;
  /// "no significant discrepancy", "missing: a, b" or "unexplained discrepancy"
  std::string verdict;
  /// Why the verdict: the final validation mean square against the floor, and for an unexplained
  /// discrepancy what the residual shows (strongest findings) and why the best candidates fall
  /// short (one line each).
  std::vector<std::string> verdict_details;
  ModelEvaluation final_model;
  double wall_seconds = 0.0;
};

/// Runs the diagnosis. Throws InputError for configuration problems (as run_system_fit); a baseline
/// fit that fails gives RunFailure.
DiagnosisResult diagnose(const system_fit::SystemFitSetup& setup, const DiagnoseOptions& options = {});

/// `hydroid diagnose` on a read configuration: InputError at "/model" unless it is a whole-system
/// fit ("model": "system"); the system fit's setup; the configuration's "diagnose" block into
/// options.candidate_settings; then diagnose().
DiagnosisResult diagnose_configuration(const fit::FitConfig& config, DiagnoseOptions options);

/// The "diagnose" block of a configuration's JSON `config` (absent: none) read against the system
/// `system` (boom or actuator; candidate_settings.h). Throws InputError located by `locator`.
CandidateSettings candidate_settings_from_config(const nlohmann::json& config, const std::string& system,
                                                 const JsonDocument& locator);

/// The effects `names` spell (hydroid diagnose --candidates). Throws InputError "WHAT: unknown effect
/// 'x'; effects: ..." for a name no effect has.
std::vector<Effect> effects_from_names(const std::vector<std::string>& names, const std::string& what);

/// The experiment that separates two candidate effects (a sentence).
std::string separating_experiment(Effect a, Effect b);

/// Ten-second summary.
std::string format_summary(const DiagnosisResult& result);

nlohmann::ordered_json to_json(const DiagnosisResult& result);

/// What a candidate adds, one line: "F_c = 412 N ± 3.1, ..." (value 4 digits, standard error 2).
std::string candidate_line(const CandidateResult& candidate);

}  // namespace hydroid::diagnosis
