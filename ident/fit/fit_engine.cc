#include "ident/fit/fit_engine.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <nlopt.hpp>
#include <numeric>
#include <random>
#include <set>

#include "ident/core/nearest_name.h"
#include "ident/core/task_runner.h"
#include "ident/core/utc_time.h"
#include "ident/fit/problem_setup.h"
#include "ident/fit/uncertainty.h"
#include "ident/io/sha256.h"
#include "ident/params/legacy_names.h"

namespace hydroid::fit {
namespace {

// A problem built at given parameter values. The scaling must outlive the problem's functors and the
// block must not move: both live behind unique_ptrs.
struct Built {
  std::unique_ptr<ScaledParameters> scaling;
  std::unique_ptr<std::vector<double>> z;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<int> tangent;  ///< parameter indices optimised by Ceres (free, not held)
  int residuals = 0;
};

/// `held[i]`: entry i is not optimised (fixed or profiled). `with_loss` false: plain least squares.
Built build(const FitJob& job, const std::vector<double>& theta, const std::vector<bool>& held, bool with_loss) {
  Built b;
  const std::size_t n = job.parameters.size();
  b.scaling = std::make_unique<ScaledParameters>();
  b.z = std::make_unique<std::vector<double>>(n);
  for (std::size_t i = 0; i < n; ++i) {
    b.scaling->scale.push_back(job.parameters[i].scale);
    (*b.z)[i] = theta[i] / job.parameters[i].scale;
  }
  b.problem = std::make_unique<ceres::Problem>();
  ResidualSink sink{b.problem.get(), b.z->data(), with_loss ? make_loss(job.loss) : nullptr};
  for (const auto& e : job.estimation)
    for (const auto& s : job.signals) job.model->add_residuals(e, s, *b.scaling, sink);
  if (sink.loss != nullptr && b.problem->NumResidualBlocks() == 0) delete sink.loss;
  b.residuals = b.problem->NumResiduals();
  if (b.problem->NumResidualBlocks() == 0) return b;

  std::vector<int> constant;
  for (std::size_t i = 0; i < n; ++i) {
    if (held[i])
      constant.push_back(static_cast<int>(i));
    else
      b.tangent.push_back(static_cast<int>(i));
  }
  double* z = b.z->data();
  if (b.tangent.empty()) {
    b.problem->SetParameterBlockConstant(z);
  } else {
    if (!constant.empty()) b.problem->SetManifold(z, new ceres::SubsetManifold(static_cast<int>(n), constant));
    for (const int i : b.tangent) set_scaled_bounds(b.problem.get(), z, i, job.parameters[static_cast<std::size_t>(i)]);
  }
  return b;
}

std::vector<double> theta_of(const FitJob& job, const Built& b) {
  std::vector<double> theta(job.parameters.size());
  for (std::size_t i = 0; i < theta.size(); ++i) theta[i] = (*b.z)[i] * job.parameters[i].scale;
  return theta;
}

double cost_of(Built& b) {
  double cost = 0.0;
  if (b.problem->NumResidualBlocks() == 0) return 0.0;
  // A model that cannot be evaluated (e.g. a diverged simulation) has no finite cost.
  if (!b.problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr))
    return std::numeric_limits<double>::infinity();
  return cost;
}

class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(std::ostream& out) : out_(out) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    out_ << fmt::format("  iteration {:>4}  cost {:>13.6e}  step {:>10.3e}  elapsed {:>7.2f} s\n", s.iteration, s.cost,
                        s.step_norm, s.cumulative_time_in_seconds)
         << std::flush;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::ostream& out_;
};

ceres::Solver::Summary solve(const FitJob& job, Built& b, int max_iterations, std::ostream* progress) {
  SolverSpec spec = job.solver;
  spec.max_iterations = max_iterations;
  ceres::Solver::Options o = solver_options(spec);
  ProgressCallback callback(progress ? *progress : std::cout);
  if (progress) {
    o.callbacks.push_back(&callback);
    o.update_state_every_iteration = false;
  }
  ceres::Solver::Summary summary;
  if (b.tangent.empty()) return summary;
  ceres::Solve(o, b.problem.get(), &summary);
  return summary;
}

std::vector<bool> held_mask(const FitJob& job, int profiled) {
  std::vector<bool> held(job.parameters.size());
  for (std::size_t i = 0; i < held.size(); ++i)
    held[i] = !job.parameters[i].free || static_cast<int>(i) == profiled;
  return held;
}

/// Log-uniform sampling for positive ranges spanning more than two decades, uniform otherwise.
double sample_in(const ParameterState& p, double u) {
  if (p.lower > 0.0 && p.upper / p.lower > 100.0)
    return std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)));
  return p.lower + u * (p.upper - p.lower);
}

/// One multistart start's outcome: where its short solve ended and at what cost.
struct StartOutcome {
  StartReport report;
  int evaluations = 0;  ///< residual evaluations of its solve
};

std::string encode_start(const StartOutcome& o) {
  const nlohmann::json j = {{"start", o.report.start},
                            {"optimum", o.report.optimum},
                            {"cost", o.report.cost},
                            {"evaluations", o.evaluations}};
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(j);  // binary64: every double exact
  return std::string(bytes.begin(), bytes.end());
}

StartOutcome decode_start(const std::string& bytes) {
  const nlohmann::json j = nlohmann::json::from_cbor(bytes);
  return {{j.at("start").get<std::vector<double>>(), j.at("optimum").get<std::vector<double>>(),
           j.at("cost").get<double>()},
          j.at("evaluations").get<int>()};
}

void global_multistart(const FitJob& job, const std::vector<bool>& held, std::vector<double>& theta, FitResult& r,
                       const RunOptions& options) {
  const int k = job.global.starts;
  std::mt19937 rng(job.global.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> starts{theta};
  std::vector<std::vector<int>> strata(job.parameters.size());
  for (auto& s : strata) {
    s.resize(static_cast<std::size_t>(k));
    std::iota(s.begin(), s.end(), 0);
    std::shuffle(s.begin(), s.end(), rng);
  }
  for (int j = 0; j < k; ++j) {
    std::vector<double> start = theta;
    for (std::size_t i = 0; i < start.size(); ++i)
      if (!held[i]) start[i] = sample_in(job.parameters[i], (strata[i][static_cast<std::size_t>(j)] + unit(rng)) / k);
    starts.push_back(start);
  }
  r.global_method = "multistart";
  // The starts' short solves, here or in other processes (options.task_runner), then the best of
  // them in start order: the same pick whichever process solved which start.
  std::vector<StartOutcome> outcomes(starts.size());
  auto report = [&](std::size_t i) {
    if (options.progress)
      *options.progress << fmt::format("  start {:>3}/{}  cost {:>13.6e}\n", i + 1, starts.size(), outcomes[i].report.cost)
                        << std::flush;
  };
  SharedTasks solves;
  solves.count = starts.size();
  solves.threads = 1;
  solves.run = [&](std::size_t i) {
    Built b = build(job, starts[i], held, true);
    const ceres::Solver::Summary s = solve(job, b, job.global.start_iterations, nullptr);
    Built plain = build(job, theta_of(job, b), held, false);
    outcomes[i] = {{starts[i], theta_of(job, b), cost_of(plain)}, s.num_residual_evaluations};
    report(i);
  };
  solves.encode = [&](std::size_t i) { return encode_start(outcomes[i]); };
  solves.decode = [&](std::size_t i, const std::string& bytes) {
    outcomes[i] = decode_start(bytes);
    report(i);
  };
  run_tasks(options.task_runner, solves);
  double best = std::numeric_limits<double>::infinity();
  for (const StartOutcome& o : outcomes) {
    r.global_evaluations += o.evaluations;
    r.starts.push_back(o.report);
    if (std::isfinite(o.report.cost) && o.report.cost < best) {
      best = o.report.cost;
      theta = o.report.optimum;
    }
  }
}

void global_nlopt(const FitJob& job, const std::vector<bool>& held, std::vector<double>& theta, FitResult& r) {
  Built b = build(job, theta, held, true);
  const std::vector<int>& free = b.tangent;
  const unsigned n = static_cast<unsigned>(free.size());
  std::vector<double> lo(n), hi(n), x(n);
  for (unsigned i = 0; i < n; ++i) {
    const ParameterState& p = job.parameters[static_cast<std::size_t>(free[i])];
    lo[i] = p.lower / p.scale;
    hi[i] = p.upper / p.scale;
    x[i] = (*b.z)[static_cast<std::size_t>(free[i])];
  }
  struct Context {
    Built* b;
    const std::vector<int>* free;
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> best_x;
    int evaluations = 0;
  } context{&b, &free, std::numeric_limits<double>::infinity(), x, 0};
  auto objective = [](unsigned n_x, const double* xs, double*, void* data) -> double {
    auto* c = static_cast<Context*>(data);
    for (unsigned i = 0; i < n_x; ++i) (*c->b->z)[static_cast<std::size_t>((*c->free)[i])] = xs[i];
    double cost = cost_of(*c->b);
    ++c->evaluations;
    if (!std::isfinite(cost)) cost = std::numeric_limits<double>::max();
    if (cost < c->best) {
      c->best = cost;
      c->best_x.assign(xs, xs + n_x);
    }
    return cost;
  };
  const std::string& name = job.global.algorithm;
  const nlopt::algorithm algorithm = name == "GN_DIRECT_L" ? nlopt::GN_DIRECT_L
                                     : name == "G_MLSL_LDS" ? nlopt::G_MLSL_LDS
                                                            : nlopt::GN_CRS2_LM;
  auto run = [&](nlopt::algorithm a, int evaluations) {
    nlopt::opt opt(a, n);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective, &context);
    opt.set_maxeval(evaluations);
    if (a == nlopt::G_MLSL_LDS) {
      nlopt::opt local(nlopt::LN_BOBYQA, n);
      local.set_xtol_rel(1e-4);
      local.set_maxeval(std::max(50, evaluations / 20));
      opt.set_local_optimizer(local);
    }
    if (a == nlopt::LN_BOBYQA) opt.set_xtol_rel(1e-8);
    std::vector<double> xx = context.best_x;
    for (unsigned i = 0; i < n; ++i) xx[i] = std::clamp(xx[i], lo[i], hi[i]);
    double f = 0.0;
    try {
      opt.optimize(xx, f);
    } catch (const std::exception&) {
      // roundoff_limited / forced stop: the best point seen so far is kept by the objective.
    }
  };
  run(algorithm, job.global.max_evaluations);
  r.global_method = "nlopt " + name;
  if (job.global.local == "LN_BOBYQA") {
    run(nlopt::LN_BOBYQA, std::max(200, job.global.max_evaluations / 4));
    r.global_method += " + LN_BOBYQA";
  }
  r.global_evaluations = context.evaluations;
  std::vector<double> start = theta;
  for (unsigned i = 0; i < n; ++i) theta[static_cast<std::size_t>(free[i])] = context.best_x[i] * job.parameters[static_cast<std::size_t>(free[i])].scale;
  Built plain = build(job, theta, held, false);
  r.starts.push_back({start, theta, cost_of(plain)});
}

std::string format_value(double v) { return fmt::format("{:.6g}", v); }

bool satisfied(const Experiment& e, const std::string& alternative) {
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = alternative.find('+', start);
    const std::string name = alternative.substr(start, plus == std::string::npos ? std::string::npos : plus - start);
    if (e.find(name) == nullptr) return false;
    if (plus == std::string::npos) return true;
    start = plus + 1;
  }
}

}  // namespace

std::vector<double> FitJob::values() const {
  std::vector<double> v;
  for (const auto& p : parameters) v.push_back(p.value);
  return v;
}

int FitJob::index(const std::string& name) const {
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].info.name == name) return static_cast<int>(i);
  return -1;
}

void resolve_sigma(SignalSpec* spec, const std::vector<Experiment>& estimation, std::vector<std::string>* notes) {
  if (spec->sigma_given) return;
  // The sidecar's sensor noise of the measured channel of the same name, when stated.
  for (const auto& e : estimation) {
    const Signal* channel = e.find(spec->name);
    if (channel != nullptr && channel->noise_std > 0.0) {
      spec->sigma = channel->noise_std;
      notes->push_back(
          fmt::format("sigma of {} = {:.4g} from the noise stated for {}", spec->name, channel->noise_std, e.path));
      return;
    }
  }
  notes->push_back("no sigma for " + spec->name + " (configuration or data sidecar): using 1 (SI unit)");
}

void require_representable_measurements(const SignalSpec& spec, const std::vector<Experiment>& experiments) {
  for (const auto& e : experiments) {
    const Signal* channel = e.find(spec.name);
    if (channel == nullptr) continue;
    for (std::size_t k = 0; k < channel->values.size(); ++k) {
      const double v = channel->values[k];
      if (std::abs(v) <= kMaxMeasurementInSigmas * spec.sigma) continue;
      throw InputError(SourceLocation{e.path, 0, 0},
                       fmt::format("signal '{}' sample {} (from 1, t = {:.6g} s) is {:.6g} {}, more than {:.0e} "
                                   "times its sigma {:.4g} {}: its squared residual would overflow the fit's cost; "
                                   "expected a measurement within that range (a unit or scaling error in the file?)",
                                   spec.name, k + 1, e.time[k], v, channel->si_unit, kMaxMeasurementInSigmas,
                                   spec.sigma, channel->si_unit));
    }
  }
}

FitJob prepare_fit(const FitConfig& config, std::vector<Experiment> estimation, std::vector<Experiment> validation,
                   const ParameterSet* start) {
  FitJob job;
  job.config_path = config.path;
  job.locator = config.locator;
  const JsonDocument& loc = job.locator;
  std::unique_ptr<FitModel> model = make_fit_model(config.model, config.options, loc, "/model", "/options");
  for (const auto& s : config.signals)
    if (s.anti_alias_cutoff > 0.0 && !model->models_sensor_filters())
      throw loc.error(s.pointer + "/anti_alias_cutoff", "model '" + config.model +
                                                            "' has no sensor dynamics; sensor filters are modelled by "
                                                            "whole-system fits (\"model\": \"system\")");
  model->adapt_to_data(estimation, &job.notes);
  job.model = std::move(model);
  job.estimation = std::move(estimation);
  job.validation = std::move(validation);
  job.loss = config.loss;
  job.global = config.global;
  job.solver = config.solver;
  job.profile = config.profile;
  job.configuration = to_json(config);

  std::vector<std::string> names;
  for (const auto& info : job.model->parameters()) {
    ParameterState p;
    p.info = info;
    p.value = info.default_value;
    p.free = info.default_free;
    p.lower = info.lower;
    p.upper = info.upper;
    p.scale = info.scale;
    if (start != nullptr) {
      if (const Parameter* s = start->find(info.name)) p.value = s->value;
    }
    names.push_back(info.name);
    job.parameters.push_back(p);
  }
  for (const auto& spec : config.parameters) {
    const int i = job.index(spec.name);
    if (i < 0) {
      std::string list;
      for (const auto& n : names) list += " " + n;
      throw loc.error(spec.pointer, "unknown parameter \"" + spec.name + "\" of model " + job.model->name() +
                                        parameter_name_suggestion(spec.name, names, job.model->parameter_set_model()) +
                                        job.model->unknown_parameter_hint(spec.name) + "; known:" + list);
    }
    ParameterState& p = job.parameters[static_cast<std::size_t>(i)];
    p.pointer = spec.pointer;
    p.free = spec.free;
    if (spec.start) p.value = *spec.start;
    if (spec.lower) p.lower = *spec.lower;
    if (spec.upper) p.upper = *spec.upper;
    if (spec.scale) p.scale = *spec.scale;
  }
  // Every parameter: its value inside its bounds (free) or its physical domain (fixed).
  for (auto& p : job.parameters) {
    const std::string where = p.pointer.empty() ? "/free" : p.pointer;
    if (p.free && !(p.lower < p.upper))
      throw loc.error(where, "parameter \"" + p.info.name + "\": lower bound " + format_value(p.lower) +
                                 " is not below upper bound " + format_value(p.upper) + " " + p.info.unit);
    if (p.value < p.lower || p.value > p.upper) {
      const std::string which = p.value < p.lower ? "lower" : "upper";
      throw loc.error(p.free && !p.pointer.empty() ? where : where,
                      "bounds exclude the start value of \"" + p.info.name + "\": " + format_value(p.value) + " " +
                          p.info.unit + " is outside [" + format_value(p.lower) + ", " + format_value(p.upper) +
                          "]" + (p.free ? "; move the start or widen the " + which + " bound" : " (its domain)"));
    }
    if (p.scale <= 0.0) p.scale = 1.0;
  }

  // Signals.
  std::vector<std::string> signal_names;
  for (const auto& s : job.model->signals()) signal_names.push_back(s.name);
  std::vector<SignalSpec> specs = config.signals;
  if (specs.empty()) {
    for (const auto& name : signal_names) {
      SignalSpec spec;
      spec.name = name;
      spec.pointer = "/signals";
      spec.sigma_given = false;
      specs.push_back(spec);
    }
    job.notes.push_back("no \"signals\" given: matching every model signal");
  }
  for (const auto& s : specs) {
    if (std::find(signal_names.begin(), signal_names.end(), s.name) == signal_names.end()) {
      const std::string near = nearest_name(s.name, signal_names);
      std::string list;
      for (const auto& n : signal_names) list += " " + n;
      throw loc.error(s.pointer, "unknown signal \"" + s.name + "\" of model " + job.model->name() +
                                     (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; known:" + list);
    }
    SignalSpec resolved = s;
    resolve_sigma(&resolved, job.estimation, &job.notes);
    require_representable_measurements(resolved, job.estimation);
    require_representable_measurements(resolved, job.validation);
    job.signals.push_back(resolved);
  }

  // Data: every experiment has what every matched signal needs.
  auto check_data = [&](const std::vector<Experiment>& list, const std::vector<ExperimentSpec>& specs) {
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Experiment& e = list[k];
      const std::string pointer = k < specs.size() ? specs[k].pointer : "/experiments";
      std::vector<std::string> available;
      for (const auto& s : e.signals) available.push_back(s.name);
      for (const auto& s : job.signals)
        for (const auto& alternatives : job.model->required_inputs(s.name)) {
          bool ok = false;
          for (const auto& a : alternatives) ok = ok || satisfied(e, a);
          if (ok) continue;
          std::string need;
          for (const auto& a : alternatives) need += (need.empty() ? "" : " or ") + a;
          std::string have;
          for (const auto& a : available) have += " " + a;
          const std::string near = nearest_name(alternatives.front(), available);
          throw loc.error(pointer, "experiment " + e.path + " lacks signal " + need + " needed for \"" + s.name +
                                       "\"" + (near.empty() ? "" : " (a column is named \"" + near + "\": map it in \"columns\"?)") +
                                       "; it has:" + have);
        }
    }
  };
  check_data(job.estimation, config.experiments);
  check_data(job.validation, config.validation);

  // Profiled parameters: at most one free.
  int profiled = -1;
  for (const auto& name : job.model->profiled_parameters()) {
    const int i = job.index(name);
    if (i >= 0 && job.parameters[static_cast<std::size_t>(i)].free) {
      if (profiled >= 0) throw loc.error("/free", "at most one profiled parameter (" + name + ") may be free");
      profiled = i;
    }
  }
  int free_count = 0;
  for (const auto& p : job.parameters) free_count += p.free ? 1 : 0;
  if (free_count == 0) throw loc.error("/free", "no free parameter: name at least one in \"free\"");

  // The data must inform every free parameter: a zero Jacobian column at the start means the
  // residuals do not depend on it (e.g. a mass with zero acceleration, an area with F recorded).
  Built b = build(job, job.values(), held_mask(job, profiled), false);
  if (b.residuals <= free_count)
    throw loc.error("/experiments", fmt::format("{} residuals cannot determine {} free parameters", b.residuals, free_count));
  if (!std::isfinite(cost_of(b)))
    throw loc.error("/free", "the model cannot be evaluated at the start values (cost is not finite)");
  const Eigen::MatrixXd j = problem_jacobian(b.problem.get());  // columns = b.tangent
  const Eigen::VectorXd norms = j.colwise().norm();
  const double largest = norms.size() ? norms.maxCoeff() : 0.0;
  for (int c = 0; c < j.cols(); ++c) {
    if (!(norms[c] <= 1e-12 * largest) && norms[c] > 0.0) continue;
    const ParameterState& p = job.parameters[static_cast<std::size_t>(b.tangent[static_cast<std::size_t>(c)])];
    throw loc.error(p.pointer.empty() ? "/free" : p.pointer,
                    "the data cannot inform free parameter \"" + p.info.name +
                        "\": no residual depends on it at the start value " + format_value(p.value) + " " + p.info.unit +
                        " (zero Jacobian column over " + std::to_string(b.residuals) +
                        " residuals); fix it in \"fixed\" or add data that excites it");
  }
  return job;
}

FitJob prepare_fit(const FitConfig& config) {
  std::vector<Experiment> estimation, validation;
  for (const auto& e : config.experiments) estimation.push_back(load_configured_experiment(e, config.locator));
  for (const auto& e : config.validation) validation.push_back(load_configured_experiment(e, config.locator));
  std::vector<std::string> notes;
  const std::optional<ParameterSet> start = read_start_parameters(config, &notes);
  FitJob job = prepare_fit(config, std::move(estimation), std::move(validation), start ? &*start : nullptr);
  job.notes.insert(job.notes.begin(), notes.begin(), notes.end());
  return job;
}

double evaluate_cost(const FitJob& job, const std::vector<double>& theta) {
  Built b = build(job, theta, std::vector<bool>(job.parameters.size(), true), false);
  return cost_of(b);
}

std::vector<quality::SignalQuality> evaluate_quality(const FitJob& job, const std::vector<Experiment>& experiments,
                                                     const std::vector<double>& theta) {
  std::vector<quality::SignalQuality> rows;
  for (const auto& e : experiments)
    for (const auto& s : job.signals) {
      const SignalComparison c = job.model->compare(e, s, theta);
      if (c.measured.size() < 2) continue;
      quality::QualityOptions qo;
      qo.noise_sigma = s.sigma_given ? s.sigma : 0.0;  // a default sigma of 1 (SI) says nothing about the sensor
      quality::SignalQuality q = quality::compute_signal_quality(c.measured, c.predicted, c.input, qo);
      if (!c.reference.empty()) quality::add_relative_error(&q, c.measured, c.predicted, c.reference, c.reference_name);
      q.experiment = e.path;
      q.signal = s.name;
      q.input = c.input_name;
      for (const auto& ms : job.model->signals())
        if (ms.name == s.name) q.unit = ms.unit;
      rows.push_back(q);
    }
  return rows;
}

FitResult run_fit(const FitJob& job, const RunOptions& options) {
  FitResult r;
  r.start = job.values();
  std::vector<double> theta = r.start;
  int profiled = -1;
  for (const auto& name : job.model->profiled_parameters()) {
    const int i = job.index(name);
    if (i >= 0 && job.parameters[static_cast<std::size_t>(i)].free) profiled = i;
  }
  const std::vector<bool> held = held_mask(job, profiled);
  r.initial_cost = evaluate_cost(job, theta);
  r.global_method = "none";

  // 1. Global stage.
  if (job.global.method == GlobalMethod::kMultistart) global_multistart(job, held, theta, r, options);
  if (job.global.method == GlobalMethod::kNlopt) global_nlopt(job, held, theta, r);

  // 2. Local solve (3. inside the profile when a parameter is profiled).
  auto local = [&](std::vector<double>& at, std::ostream* progress) {
    Built b = build(job, at, held, true);
    ceres::Solver::Summary s = solve(job, b, job.solver.max_iterations, progress);
    at = theta_of(job, b);
    Built plain = build(job, at, held, false);
    return std::make_pair(cost_of(plain), s);
  };
  if (profiled >= 0) {
    const ParameterState& p = job.parameters[static_cast<std::size_t>(profiled)];
    r.profiled_parameter = p.info.name;
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<double> best = theta;
    auto scan = [&](double from, double to, int points) {
      for (int k = 0; k < points; ++k) {
        std::vector<double> at = best;
        at[static_cast<std::size_t>(profiled)] = points == 1 ? from : from + (to - from) * k / (points - 1);
        const double c = local(at, nullptr).first;
        r.profile.push_back({at[static_cast<std::size_t>(profiled)], c});
        if (c < best_cost) {
          best_cost = c;
          best = at;
        }
      }
    };
    scan(p.lower, p.upper, job.profile.points);
    const double step = (p.upper - p.lower) / std::max(1, job.profile.points - 1);
    const double centre = best[static_cast<std::size_t>(profiled)];
    if (job.profile.refine_points > 0)
      scan(std::max(p.lower, centre - step), std::min(p.upper, centre + step), job.profile.refine_points);
    // Sorted, one point per value (the fine grid repeats coarse points): the lower cost is kept.
    auto tidy = [&] {
      std::sort(r.profile.begin(), r.profile.end(), [](const ProfilePoint& a, const ProfilePoint& b) {
        return a.value < b.value || (a.value == b.value && a.cost < b.cost);
      });
      const double tolerance = 1e-9 * (p.upper - p.lower);
      std::vector<ProfilePoint> unique;
      for (const auto& pt : r.profile)
        if (unique.empty() || pt.value - unique.back().value > tolerance) unique.push_back(pt);
      r.profile = unique;
    };
    tidy();
    // Vertex of the parabola through the best point and its neighbours (sub-grid resolution).
    std::size_t m = 0;
    for (std::size_t q = 0; q < r.profile.size(); ++q)
      if (r.profile[q].cost < r.profile[m].cost) m = q;
    if (m > 0 && m + 1 < r.profile.size()) {
      const double x0 = r.profile[m - 1].value, x1 = r.profile[m].value, x2 = r.profile[m + 1].value;
      const double y0 = r.profile[m - 1].cost, y1 = r.profile[m].cost, y2 = r.profile[m + 1].cost;
      r.profile_curvature = ((y2 - y1) / (x2 - x1) - (y1 - y0) / (x1 - x0)) / (x2 - x0);
      const double denominator = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
      if (denominator != 0.0) {
        const double vertex =
            x1 - 0.5 * ((x1 - x0) * (x1 - x0) * (y1 - y2) - (x1 - x2) * (x1 - x2) * (y1 - y0)) / denominator;
        if (vertex > x0 && vertex < x2) scan(vertex, vertex, 1);
      }
      tidy();
    }
    theta = best;
  }
  auto [cost, summary] = local(theta, options.progress);
  r.summary = summary;
  r.cost = cost;
  r.estimate = theta;

  if (!std::isfinite(cost) || (!summary.IsSolutionUsable() && !held.empty() && summary.termination_type == ceres::FAILURE)) {
    r.success = false;
    r.message = "the solver failed: " + summary.message + fmt::format(" (cost {})", cost);
    return r;
  }
  r.success = true;
  r.message = summary.message;
  const int iterations = std::max<int>(1, static_cast<int>(summary.iterations.size()) - 1);
  r.residual_evaluations_per_iteration = static_cast<double>(summary.num_residual_evaluations) / iterations;
  r.jacobian_evaluations_per_iteration = static_cast<double>(summary.num_jacobian_evaluations) / iterations;
  if (summary.termination_type == ceres::NO_CONVERGENCE)
    r.warnings.push_back(fmt::format("the solver stopped at the iteration limit ({}) before converging",
                                     job.solver.max_iterations));

  // 4. Uncertainty. Covariance and Jacobian of the plain least-squares problem at the estimate.
  Built b = build(job, theta, held, false);
  r.residuals = b.residuals;
  for (std::size_t i = 0; i < job.parameters.size(); ++i)
    if (job.parameters[i].free) {
      r.free_names.push_back(job.parameters[i].info.name);
      ++r.free_count;
    }
  r.residual_variance = residual_variance(cost, r.residuals, r.free_count);
  const std::size_t n = job.parameters.size();
  // Free parameters in the covariance: the Ceres-optimised ones; a profiled parameter gets its
  // standard error from the curvature of the profile instead.
  std::vector<int> free_index;
  std::vector<UncertainParameter> free;
  for (std::size_t i = 0; i < n; ++i)
    if (job.parameters[i].free) {
      free_index.push_back(static_cast<int>(i));
      const ParameterState& p = job.parameters[i];
      free.push_back({p.info.name, r.estimate[i], p.lower, p.upper, p.scale});
    }
  // With nothing left to Ceres (a profiled parameter alone) the covariance is zero, not missing.
  const Eigen::Index nf = static_cast<Eigen::Index>(free.size());
  std::optional<Eigen::MatrixXd> cov_free;
  if (b.tangent.empty())
    cov_free = Eigen::MatrixXd::Zero(nf, nf);
  else if (const auto cov_z = solver_covariance(b.problem.get(), b.z->data(), static_cast<int>(n)))
    cov_free = (*cov_z)(free_index, free_index);
  Uncertainty u = uncertainty(free, cov_free, r.residual_variance,
                              "the covariance of the estimate could not be computed (the Jacobian at the estimate is "
                              "not usable; see the rank warnings below)");
  for (std::size_t a = 0; a < free.size(); ++a) {
    if (free_index[a] != profiled) continue;
    // cost ~ c0 + k (p - p0)^2 near the optimum (k from the fine grid); one sigma where the cost
    // rises by s^2/2 (the chi-square rises by 1 at the residual variance).
    u.standard_error[a] = r.profile_curvature > 0.0
                              ? std::optional<double>(std::sqrt(0.5 * r.residual_variance / r.profile_curvature))
                              : std::nullopt;
  }
  // Rank of the (column-scaled) Jacobian: null-space directions name the combinations the data
  // cannot separate.
  if (!b.tangent.empty()) {
    std::vector<std::string> columns;
    for (int i : b.tangent) columns.push_back(job.parameters[static_cast<std::size_t>(i)].info.name);
    for (auto& w : rank_warnings(problem_jacobian(b.problem.get()), columns)) u.warnings.push_back(std::move(w));
  }
  r.covariance = std::move(u.covariance);
  r.standard_error = std::move(u.standard_error);
  r.correlation = std::move(u.correlation);
  for (auto& w : u.warnings) r.warnings.push_back(std::move(w));

  // 5. Quality.
  r.estimation_quality = evaluate_quality(job, job.estimation, theta);
  r.validation_quality = evaluate_quality(job, job.validation, theta);
  return r;
}

ParameterSet to_parameter_set(const FitJob& job, const FitResult& result) {
  ParameterSet set;
  set.model = job.model->parameter_set_model();
  std::size_t a = 0;
  for (std::size_t i = 0; i < job.parameters.size(); ++i) {
    const ParameterState& p = job.parameters[i];
    Parameter out;
    out.name = p.info.name;
    out.value = result.estimate.empty() ? p.value : result.estimate[i];
    out.unit = p.info.unit;
    out.free = p.free;
    out.description = p.info.description;
    if (p.free) {
      if (a < result.standard_error.size()) out.standard_error = result.standard_error[a];
      out.lower = p.lower;
      out.upper = p.upper;
      ++a;
    }
    set.parameters.push_back(out);
  }
  for (const auto& d : job.model->derived(result.estimate.empty() ? job.values() : result.estimate)) {
    Parameter out;
    out.name = d.name;
    out.value = d.value;
    out.unit = d.unit;
    out.description = d.description;
    set.parameters.push_back(out);
  }
  set.effects = job.model->effects();
  set.structure = job.model->structure();
  set.hydroid_version = HYDROID_VERSION;
  set.created = iso8601_utc_now();
  for (const auto* list : {&job.estimation, &job.validation})
    for (const auto& e : *list) set.datasets.push_back({e.path, e.sha256});
  set.fit_configuration = job.configuration;
  nlohmann::json q;
  q["cost"] = result.cost;
  q["initial_cost"] = result.initial_cost;
  q["residuals"] = result.residuals;
  q["free_parameters"] = result.free_count;
  q["residual_variance"] = result.residual_variance;
  q["solver"] = {{"termination", ceres::TerminationTypeToString(result.summary.termination_type)},
                 {"iterations", result.summary.iterations.size()},
                 {"residual_evaluations_per_iteration", result.residual_evaluations_per_iteration},
                 {"jacobian_evaluations_per_iteration", result.jacobian_evaluations_per_iteration}};
  q["global_stage"] = {{"method", result.global_method}, {"starts", result.starts.size()},
                       {"evaluations", result.global_evaluations}};
  if (!result.profile.empty()) {
    nlohmann::json profile = nlohmann::json::array();
    for (const auto& pt : result.profile) profile.push_back({pt.value, pt.cost});
    q["profile"] = {{"parameter", result.profiled_parameter}, {"value_cost", profile}};
  }
  q["estimation"] = nlohmann::json::array();
  for (const auto& row : result.estimation_quality) q["estimation"].push_back(quality::to_json(row));
  q["validation"] = nlohmann::json::array();
  for (const auto& row : result.validation_quality) q["validation"].push_back(quality::to_json(row));
  q["warnings"] = result.warnings;
  if (const nlohmann::json options = job.model->resolved_options(); !options.is_null()) q["options"] = options;
  set.fit_quality = q;
  nlohmann::json matrix = nlohmann::json::array();
  for (Eigen::Index i = 0; i < result.correlation.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < result.correlation.cols(); ++k) row.push_back(result.correlation(i, k));
    matrix.push_back(row);
  }
  set.correlation = {{"names", result.free_names}, {"matrix", matrix}};
  return set;
}

std::string format_fit_summary(const FitJob& job, const FitResult& r) {
  std::string out;
  if (!r.success) return "model " + job.model->name() + ": fit failed: " + r.message + "\n";
  out += fmt::format("model {}  ({} experiment(s), {} residuals, {} free parameters)\n", job.model->name(),
                     job.estimation.size(), r.residuals, r.free_count);
  for (const auto& note : job.notes) out += "note: " + note + "\n";
  if (!r.starts.empty()) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int at_best = 0;
    for (const auto& s : r.starts) {
      lo = std::min(lo, s.cost);
      hi = std::max(hi, s.cost);
    }
    for (const auto& s : r.starts) at_best += s.cost <= lo * (1.0 + 1e-3) + 1e-12 ? 1 : 0;
    out += fmt::format("global stage: {}, {} start(s), {} cost evaluations; optima cost {:.6g} .. {:.6g}, {} within 0.1 % of the best\n",
                       r.global_method, r.starts.size(), r.global_evaluations, lo, hi, at_best);
    if (r.starts.size() > 1) {
      out += "  spread of the start optima (min .. max):";
      for (std::size_t i = 0; i < job.parameters.size(); ++i) {
        if (!job.parameters[i].free) continue;
        double a = std::numeric_limits<double>::infinity(), b = -a;
        for (const auto& s : r.starts) {
          a = std::min(a, s.optimum[i]);
          b = std::max(b, s.optimum[i]);
        }
        out += fmt::format(" {} {:.4g}..{:.4g};", job.parameters[i].info.name, a, b);
      }
      out += "\n";
    }
  }
  out += fmt::format("solver: {} after {} iterations, cost {:.6g} -> {:.6g} (start {:.6g}); {:.2f} residual and {:.2f} "
                     "Jacobian evaluations per iteration\n",
                     ceres::TerminationTypeToString(r.summary.termination_type),
                     std::max<int>(0, static_cast<int>(r.summary.iterations.size()) - 1), r.summary.initial_cost,
                     r.cost, r.initial_cost, r.residual_evaluations_per_iteration, r.jacobian_evaluations_per_iteration);
  out += fmt::format("residual variance s^2 = 2 cost/(m - n) = {:.4g} (about 1 when the sigmas match the noise)\n",
                     r.residual_variance);
  if (!r.profile.empty()) {
    out += "profile of " + r.profiled_parameter + " (value: cost):";
    std::size_t best = 0;
    for (std::size_t k = 0; k < r.profile.size(); ++k)
      if (r.profile[k].cost < r.profile[best].cost) best = k;
    const std::size_t from = best >= 4 ? best - 4 : 0, to = std::min(r.profile.size(), best + 5);
    for (std::size_t k = from; k < to; ++k)
      out += fmt::format(" {:.5g}:{:.5g}{}", r.profile[k].value, r.profile[k].cost, k == best ? "*" : "");
    out += fmt::format("  ({} points)\n", r.profile.size());
  }
  out += fmt::format("\n  {:<26} {:>14} {:>12} {:>8} {:<8} {:>12} {:>12}\n", "parameter", "value", "std. error", "rel.",
                     "unit", "start", "bounds");
  std::size_t a = 0;
  for (std::size_t i = 0; i < job.parameters.size(); ++i) {
    const ParameterState& p = job.parameters[i];
    if (p.free) {
      const auto& se = r.standard_error[a++];
      const double v = r.estimate[i];
      out += fmt::format("  {:<26} {:>14.6g} {:>12} {:>8} {:<8} {:>12.4g} [{:.4g}, {:.4g}]\n", p.info.name, v,
                         se ? fmt::format("{:.3g}", *se) : std::string("-"),
                         se && v != 0.0 ? fmt::format("{:.2f}%", 100.0 * *se / std::abs(v)) : std::string("-"),
                         p.info.unit, r.start[i], p.lower, p.upper);
    } else {
      out += fmt::format("  {:<26} {:>14.6g} {:>12} {:>8} {:<8}\n", p.info.name, r.estimate[i], "fixed", "", p.info.unit);
    }
  }
  std::string missing;
  for (std::size_t k = 0; k < r.standard_error.size(); ++k)
    if (!r.standard_error[k]) missing += (missing.empty() ? "" : ", ") + r.free_names[k];
  if (!missing.empty()) {
    out += "  std. error '-' (" + missing + "): " +
           (r.profile.empty() || missing != r.profiled_parameter
                ? "the covariance gives none (a rank-deficient Jacobian: the data do not determine it; see the "
                  "warnings below)"
                : "the cost profile has no curvature at the optimum (flat: the data do not determine it)") +
           "\n";
  }
  if (r.free_count > 1) {
    out += "\n  correlation:\n";
    for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
      out += fmt::format("  {:<26}", r.free_names[static_cast<std::size_t>(i)]);
      for (Eigen::Index k = 0; k <= i; ++k) out += fmt::format(" {:+.2f}", r.correlation(i, k));
      out += "\n";
    }
  }
  out += "\n";
  for (const auto& w : r.warnings) out += "warning: " + w + "\n";
  if (!r.warnings.empty()) out += "\n";
  out += quality::format_quality_table(r.estimation_quality, "fit quality, estimation data:");
  if (!r.validation_quality.empty())
    out += quality::format_quality_table(r.validation_quality, "fit quality, validation data:");
  return out;
}

}  // namespace hydroid::fit
