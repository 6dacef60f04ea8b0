#include "ident/frequency/frequency_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "ident/core/nearest_name.h"
#include "ident/core/utc_time.h"
#include "ident/data/experiment.h"
#include "ident/fit/fit_model.h"
#include "ident/frequency/frf_io.h"
#include "ident/io/input_file.h"
#include "ident/io/sha256.h"
#include "ident/params/legacy_names.h"
#include "models/linear/valve_lag.h"

namespace hydroid::frequency {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string> kOptionKeys{"stage",    "input",         "output",       "reference",
                                           "segment",  "overlap",       "window",       "periodic",
                                           "skip_periods", "band",      "minimum_coherence", "max_delay",
                                           "max_iterations", "valve_parameters", "mechanics_parameters",
                                           "dc_gain"};

const ParameterInfo* find_row(const std::string& name) {
  for (const auto& r : linear::kValveDynamicsTable)
    if (name == r.name) return &r;
  for (const auto& r : linear::kMechanicalTable)
    if (name == r.name) return &r;
  for (const auto& r : linear::kHydraulicTable)
    if (name == r.name) return &r;
  for (const auto& r : linear::kValveLagTable)
    if (name == r.name) return &r;
  return nullptr;
}

std::string resolve(const std::string& config_path, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(config_path).parent_path() / p).lexically_normal().string();
}

/// An FRF file starts (after '#' comments and blank lines) with a frequency column.
bool looks_like_frf_file(const std::string& path) {
  if (fs::path(path).extension() == ".mat") return false;
  check_input_file(path, "data file", InputFileKind::data);  // not a FIFO or /dev/zero read line by line
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::string first = line.substr(0, line.find(','));
    first.erase(std::remove_if(first.begin(), first.end(), [](unsigned char c) { return std::isspace(c); }),
                first.end());
    std::transform(first.begin(), first.end(), first.begin(), [](unsigned char c) { return std::tolower(c); });
    return first == "f_hz" || first == "f" || first == "freq" || first == "frequency";
  }
  return false;
}

class OptionReader {
 public:
  OptionReader(const json& options, const JsonDocument& locator) : o_(options), loc_(locator) {}

  std::string pointer(const std::string& key) const { return json_pointer("/options", key); }
  bool has(const std::string& key) const { return o_.contains(key); }
  JsonDocument const& locator() const { return loc_; }

  std::string string(const std::string& key) const {
    const json& v = o_.at(key);
    if (!v.is_string() || v.get<std::string>().empty())
      throw loc_.error(pointer(key), "expected a non-empty string, found " + v.dump());
    return v.get<std::string>();
  }
  double number(const std::string& key, double lower, double upper, const std::string& what) const {
    const json& v = o_.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lower || v.get<double>() > upper)
      throw loc_.error(pointer(key), "expected " + what + ", found " + v.dump());
    return v.get<double>();
  }
  std::size_t count(const std::string& key, long lower, const std::string& what) const {
    const json& v = o_.at(key);
    if (!v.is_number_integer() || v.get<long>() < lower)
      throw loc_.error(pointer(key), "expected " + what + ", found " + v.dump());
    return static_cast<std::size_t>(v.get<long>());
  }

 private:
  const json& o_;
  const JsonDocument& loc_;
};

/// Known values: "fixed" entries, then the parameter files in order.
class KnownValues {
 public:
  KnownValues(const fit::FitConfig& config, const std::vector<std::pair<std::string, ParameterSet>>& files)
      : config_(config), files_(files) {}

  /// A "fixed" entry the stage never read is a misplaced key (docs/frequency.md): an error at it.
  void require_all_fixed_read(const std::string& stage) const {
    for (const auto& p : config_.parameters) {
      if (p.free || std::find(read_.begin(), read_.end(), p.name) != read_.end()) continue;
      std::string reads;
      for (const auto& name : read_) reads += (reads.empty() ? "" : ", ") + name;
      throw config_.locator.error(p.pointer, "\"" + p.name + "\" is fixed, but the " + stage +
                                                 " stage does not read it (its known values: " +
                                                 (reads.empty() ? std::string("none") : reads) +
                                                 "); remove it, or fit the stage that uses it");
    }
  }

  double get(const std::string& name, const std::string& needed_by) const {
    read_.push_back(name);
    for (const auto& p : config_.parameters)
      if (!p.free && p.name == name && p.start) return *p.start;
    for (const auto& [path, set] : files_)
      if (const Parameter* p = set.find(name)) return p->value;
    std::string sources = "\"fixed\"";
    for (const auto& f : files_) sources += ", " + f.first;
    throw config_.locator.error("/fixed", "the " + needed_by + " stage needs the known value \"" + name +
                                              "\" (SI); give it in \"fixed\" or in a parameter file (looked in " +
                                              sources + ")");
  }

  /// Covariance of the known values `names` [SI]: each one's standard error in the file `get`
  /// took it from, correlated as that file's correlation matrix says; 0 for a value in "fixed"
  /// (declared exact) or a file without a standard error for it.
  Eigen::MatrixXd covariance(const std::vector<std::string>& names) const {
    const Eigen::Index n = static_cast<Eigen::Index>(names.size());
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
    std::vector<const ParameterSet*> source(names.size(), nullptr);
    std::vector<double> sd(names.size(), 0.0);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (in_fixed(names[i])) continue;
      for (const auto& [path, set] : files_)
        if (const Parameter* p = set.find(names[i])) {
          source[i] = &set;
          if (p->standard_error && std::isfinite(*p->standard_error)) sd[i] = *p->standard_error;
          break;
        }
    }
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t j = 0; j < names.size(); ++j) {
        const double r = i == j ? 1.0 : source[i] != nullptr && source[i] == source[j]
                                            ? correlation_in(*source[i], names[i], names[j])
                                            : 0.0;
        c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = r * sd[i] * sd[j];
      }
    return c;
  }

 private:
  bool in_fixed(const std::string& name) const {
    for (const auto& p : config_.parameters)
      if (!p.free && p.name == name && p.start) return true;
    return false;
  }
  /// The correlation of a and b in `set`'s {"names", "matrix"} (0 when either is not listed).
  static double correlation_in(const ParameterSet& set, const std::string& a, const std::string& b) {
    const nlohmann::json& c = set.correlation;
    if (!c.is_object() || !c.contains("names") || !c.contains("matrix")) return 0.0;
    const auto& names = c["names"];
    std::ptrdiff_t ia = -1, ib = -1;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == a) ia = static_cast<std::ptrdiff_t>(k);
      if (names[k] == b) ib = static_cast<std::ptrdiff_t>(k);
    }
    if (ia < 0 || ib < 0) return 0.0;
    const nlohmann::json& v = c["matrix"][static_cast<std::size_t>(ia)][static_cast<std::size_t>(ib)];
    return v.is_number() ? v.get<double>() : 0.0;
  }

  const fit::FitConfig& config_;
  const std::vector<std::pair<std::string, ParameterSet>>& files_;
  mutable std::vector<std::string> read_;  ///< names asked for, in order
};

/// {"names": names, "matrix": the correlation of `covariance`} (rows/columns in names' order).
nlohmann::json correlation_json(const std::vector<std::string>& names, const Eigen::MatrixXd& covariance) {
  nlohmann::json matrix = nlohmann::json::array();
  for (Eigen::Index i = 0; i < covariance.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < covariance.cols(); ++j) {
      const double d = std::sqrt(covariance(i, i) * covariance(j, j));
      row.push_back(i == j ? 1.0 : d > 0.0 ? std::clamp(covariance(i, j) / d, -1.0, 1.0) : 0.0);
    }
    matrix.push_back(row);
  }
  return {{"names", names}, {"matrix", matrix}};
}

std::string si_unit_of(const Experiment& e, const std::string& name) {
  const Signal* s = e.find(name);
  return s == nullptr ? "" : s->si_unit;
}

void require_signal(const Experiment& e, const std::string& name, const JsonDocument& loc,
                    const std::string& pointer) {
  if (e.find(name) != nullptr) return;
  std::vector<std::string> names;
  std::string list;
  for (const auto& s : e.signals) {
    names.push_back(s.name);
    list += " " + s.name;
  }
  const std::string near = nearest_name(name, names);
  throw loc.error(pointer, "signal \"" + name + "\" is not in " + e.path +
                               (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; it has:" + list);
}

std::complex<double> to_std(const linear::ComplexPair<double>& z) { return {z.re, z.im}; }

FrequencyParameter derived(const std::string& name, const std::string& unit, const std::string& description,
                           double linear_value, double refined, double sigma, bool free = false) {
  FrequencyParameter p;
  p.name = name;
  p.unit = unit;
  p.description = description;
  p.linear = linear_value;
  p.refined = refined;
  p.sigma = sigma;
  p.free = free;
  return p;
}

/// A parameter of the appendix tables (unit and description from its row).
FrequencyParameter row(const std::string& name, double linear_value, double refined, double sigma, bool free) {
  const ParameterInfo* info = find_row(name);
  return derived(name, info != nullptr ? info->unit : "", info != nullptr ? info->description : "", linear_value,
                 refined, sigma, free);
}

/// Costs, response errors and line count of a mechanical or hydraulic fit (linear LS, refined).
template <typename Fit>
void take_linear_and_refined(const Fit& f, FrequencyFitOutcome* o) {
  o->linear_cost = f.linear_cost;
  o->refined_cost = f.refined_cost;
  o->linear_error = f.linear_error;
  o->refined_error = f.refined_error;
  o->lines = f.lines;
}

json error_json(const ResponseError& e) {
  return {{"lines", e.lines},
          {"rms_magnitude_db", e.rms_magnitude_db},
          {"max_magnitude_db", e.max_magnitude_db},
          {"rms_phase_deg", e.rms_phase_deg},
          {"max_phase_deg", e.max_phase_deg}};
}

/// The valve candidates: parameters, cost, BIC, and the choice.
std::string format_valve_selection(const ValveSelection& v) {
  std::string out = fmt::format("\n  valve model candidates ({}; BIC = chi^2 + k ln n, n = {}):\n",
                                v.candidates.front().free_gain ? "static gain K free" : "K = 1", v.residuals);
  out += fmt::format("  {:<22} {:>3} {:>12} {:>12}  {}\n", "model", "k", "cost", "BIC", "parameters (1 sigma)");
  for (std::size_t m = 0; m < v.candidates.size(); ++m) {
    const ValveModelFit& c = v.candidates[m];
    if (!c.ok) {
      out += fmt::format("  {:<22} failed: {}\n", valve_model_name(c.model), c.reason);
      continue;
    }
    std::string values;
    for (std::size_t i = 0; i < c.names.size(); ++i)
      values += fmt::format("{}{} = {:.6g} ({})", i == 0 ? "" : ", ", c.names[i], c.value[i],
                            c.covariance_ok ? fmt::format("{:.3g}", c.sigma[i]) : std::string("1 sigma: rank-deficient"));
    out += fmt::format("{} {:<22} {:>3} {:>12.5g} {:>12.5g}  {}\n", m == v.chosen ? " *" : "  ",
                       valve_model_name(c.model), c.names.size(), c.cost, c.criterion, values);
    if (!c.covariance_ok)  // why there is no 1 sigma
      out += fmt::format("  {:<22}     the covariance is rank deficient at this estimate: {}\n", "",
                         c.rank_deficiency.empty() ? std::string("no single direction stands out") : c.rank_deficiency);
  }
  out += fmt::format("  chosen: {} = {}: {}\n", valve_model_name(v.chosen_fit().model),
                     valve_model_formula(v.chosen_fit().model), v.why);
  return out;
}

}  // namespace

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::kValve: return "valve";
    case Stage::kMechanical: return "mechanical";
    case Stage::kHydraulic: return "hydraulic";
  }
  return "?";
}

std::string what_is_fitted(Stage stage) {
  switch (stage) {
    case Stage::kValve: return "valve spool V(s) = x/u, eq. (17)";
    case Stage::kMechanical: return "mechanics G(s) = piston acceleration / yc, (A8), (A15)";
    case Stage::kHydraulic: return "actuator H(s) = yc/u, (A32)-(A38)";
  }
  return "";
}

FrequencyFitSetup setup_frequency_fit(const fit::FitConfig& config) {
  const JsonDocument& loc = config.locator;
  if (config.model != "frequency")
    throw loc.error("/model", "a frequency-domain fit needs \"model\": \"frequency\" (found \"" + config.model + "\")");
  FrequencyFitSetup s;
  s.config_path = config.path;
  s.configuration = fit::to_json(config);
  const OptionReader r(config.options, loc);
  for (const auto& [key, value] : config.options.items()) {
    (void)value;
    if (std::find(kOptionKeys.begin(), kOptionKeys.end(), key) != kOptionKeys.end()) continue;
    const std::string near = nearest_name(key, kOptionKeys);
    std::string list;
    for (const auto& k : kOptionKeys) list += " " + k;
    throw loc.error(r.pointer(key), "unknown option \"" + key + "\" of the frequency fit" +
                                        (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; expected:" + list);
  }

  if (!r.has("stage")) throw loc.error("/options", "missing \"stage\": \"valve\", \"mechanical\" or \"hydraulic\"");
  const std::string stage = r.string("stage");
  if (stage == "valve")
    s.stage = Stage::kValve;
  else if (stage == "mechanical")
    s.stage = Stage::kMechanical;
  else if (stage == "hydraulic")
    s.stage = Stage::kHydraulic;
  else {
    const std::string near = nearest_name(stage, {"valve", "mechanical", "hydraulic"});
    throw loc.error(r.pointer("stage"), "unknown stage \"" + stage + "\"" +
                                            (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                            "; expected \"valve\", \"mechanical\" or \"hydraulic\"");
  }
  for (const char* key : {"input", "output"})
    if (!r.has(key))
      throw loc.error("/options", std::string("missing \"") + key + "\": the FRF's " + key +
                                      " signal (valve: x over u, mechanical: a over y, hydraulic: y over u)");
  s.input = r.string("input");
  s.output = r.string("output");
  if (r.has("reference")) s.reference = r.string("reference");

  if (r.has("segment")) s.frf.segment_length = r.count("segment", 16, "an integer >= 16 (samples per segment)");
  if (r.has("overlap")) s.frf.overlap = r.number("overlap", 0.0, 0.95, "a fraction in [0, 0.95]");
  if (r.has("window")) {
    const std::string w = r.string("window");
    if (w == "hann")
      s.frf.window = Window::hann;
    else if (w == "rect")
      s.frf.window = Window::rectangular;
    else
      throw loc.error(r.pointer("window"), "expected \"hann\" or \"rect\", found \"" + w + "\"");
  }
  if (r.has("periodic")) s.frf.period_samples = r.count("periodic", 0, "an integer >= 0 (period in samples; 0 = Welch)");
  if (r.has("skip_periods")) s.frf.skip_periods = r.count("skip_periods", 0, "an integer >= 0");
  if (const std::string why = s.frf.Validate(); !why.empty()) throw loc.error("/options", "FRF estimation: " + why);

  if (r.has("band")) {
    const json& b = config.options.at("band");
    const bool shape = b.is_array() && b.size() == 2 && b[0].is_number() && b[1].is_number();
    if (!shape || !(b[0].get<double>() >= 0.0) || !(b[1].get<double>() > b[0].get<double>()) ||
        !std::isfinite(b[1].get<double>()))
      throw loc.error(r.pointer("band"), "expected [lower, upper] in Hz with 0 <= lower < upper, found " + b.dump());
    s.fit.minimum_frequency = b[0].get<double>();
    s.fit.maximum_frequency = b[1].get<double>();
  }
  if (r.has("minimum_coherence"))
    s.fit.minimum_coherence = r.number("minimum_coherence", 0.0, 0.999999, "a coherence in [0, 1)");
  if (r.has("max_delay")) s.fit.max_delay = r.number("max_delay", 1e-9, 10.0, "a delay > 0 [s]");
  if (r.has("max_iterations"))
    s.fit.max_iterations = static_cast<int>(r.count("max_iterations", 1, "an integer >= 1"));

  if (r.has("dc_gain")) {
    const json& g = config.options.at("dc_gain");
    if (!g.is_string() || (g.get<std::string>() != "free" && g.get<std::string>() != "fixed"))
      throw loc.error(r.pointer("dc_gain"), "expected \"free\" (fit the valve's static gain K) or \"fixed\" "
                                           "(K = 1, eq. 17), found " + g.dump());
    s.fit.valve_free_gain = g.get<std::string>() == "free";
    if (s.stage != Stage::kValve)
      throw loc.error(r.pointer("dc_gain"), "\"dc_gain\" applies to the valve stage only");
  }

  for (const auto& p : config.parameters)
    if (p.free)
      throw loc.error(p.pointer, "a frequency fit decides its free parameters by the stage; list known values in "
                                 "\"fixed\" instead");
  if (!config.validation.empty())
    throw loc.error("/validation", "a frequency fit takes no validation data (its errors are reported over the band)");
  if (!config.signals.empty())
    throw loc.error("/signals", "a frequency fit weights each line by its own FRF error; \"signals\" does not apply");
  if (config.experiments.size() != 1)
    throw loc.error("/experiments", "a frequency fit takes exactly one experiment (found " +
                                        std::to_string(config.experiments.size()) + ")");

  // The experiment: an FRF file or time data.
  const fit::ExperimentSpec& spec = config.experiments.front();
  s.experiment_path = spec.path;
  if (!fs::exists(spec.path)) throw loc.error(spec.pointer, "data file " + spec.path + " does not exist");
  try {
    s.experiment_is_frf = looks_like_frf_file(spec.path);
  } catch (const InputError& e) {
    fit::rethrow_naming_key(e, loc, spec.pointer, "the data file");
  }
  if (s.experiment_is_frf) {
    for (const char* key : {"reference", "segment", "overlap", "window", "periodic", "skip_periods"})
      if (r.has(key))
        throw loc.error(r.pointer(key), std::string("\"") + key + "\" applies to time data; " + spec.path +
                                            " is already an FRF file");
    s.measured = read_frf_csv(spec.path);
    s.sha256 = sha256_of_file(spec.path);
  } else {
    s.time_data = fit::load_configured_experiment(spec, loc);
    const Experiment& e = s.time_data;
    require_signal(e, s.input, loc, r.pointer("input"));
    require_signal(e, s.output, loc, r.pointer("output"));
    if (!s.reference.empty()) require_signal(e, s.reference, loc, r.pointer("reference"));
    // A stage reads its signals in their model roles (u, x normalised; y in m; pA in Pa ...).
    const std::string stage_reads = "the frequency fit's " + std::string(stage_name(s.stage)) + " stage (configuration ";
    e.require(s.input, stage_reads + r.pointer("input") + ")");
    e.require(s.output, stage_reads + r.pointer("output") + ")");
    if (!e.uniform_sampling)
      throw loc.error(spec.pointer, e.path + " is not uniformly sampled; an FRF needs uniform sampling");
    s.input_unit = si_unit_of(e, s.input);
    s.output_unit = si_unit_of(e, s.output);
    s.sha256 = e.sha256;
    // The automatic segment length follows the band (frf.h, SegmentChoice).
    s.frf.band_lower = s.fit.minimum_frequency;
    s.frf.band_upper = s.fit.maximum_frequency;
    s.estimate = s.reference.empty()
                     ? estimate_frf(e, s.input, s.output, s.frf)
                     : estimate_frf_with_reference(e.require_any_unit(s.reference, "reference"),
                                                   e.require_any_unit(s.input, "input"),
                                                   e.require_any_unit(s.output, "output"), e.sample_period, s.frf);
    if (!s.estimate.ok) throw loc.error(spec.pointer, "cannot estimate the FRF from " + e.path + ": " + s.estimate.reason);
    s.measured = s.estimate.frf;
  }
  std::size_t in_band = 0;
  for (double f : s.measured.frequency) in_band += f >= s.fit.minimum_frequency && f <= s.fit.maximum_frequency ? 1 : 0;
  if (in_band < 4 && !s.measured.frequency.empty())
    throw loc.error(r.has("band") ? r.pointer("band") : std::string("/options"),
                    fmt::format("{} FRF lines lie in the band [{:g}, {:g}] Hz (the FRF has {:g} .. {:g} Hz); a fit "
                                "needs at least 4",
                                in_band, s.fit.minimum_frequency, s.fit.maximum_frequency, s.measured.frequency.front(),
                                s.measured.frequency.back()));

  // Known values.
  std::vector<std::pair<std::string, ParameterSet>> files;
  for (const char* key : {"valve_parameters", "mechanics_parameters"})
    if (r.has(key)) {
      const std::string path = resolve(config.path, r.string(key));
      if (!fs::exists(path)) throw loc.error(r.pointer(key), "parameter file " + path + " does not exist");
      ParameterSet set = read_parameter_set(path);
      translate_legacy_names(&set, &s.notes);
      files.emplace_back(path, std::move(set));
    }
  // One file at a time: each file's hash goes into the provenance.
  for (const fit::StartFile& start : config.start_files) files.emplace_back(start.path, fit::read_start_file(start, loc, &s.notes));
  for (const auto& f : files) s.parameter_files.push_back(f.first);
  for (const auto& p : config.parameters)
    if (find_row(p.name) == nullptr) {
      std::vector<std::string> names;
      for (const auto& t : linear::kValveDynamicsTable) names.push_back(t.name);
      for (const auto& t : linear::kMechanicalTable) names.push_back(t.name);
      for (const auto& t : linear::kHydraulicTable) names.push_back(t.name);
      throw loc.error(p.pointer, "unknown parameter \"" + p.name + "\" of the frequency fit" +
                                     parameter_name_suggestion(p.name, names, "frequency"));
    }
  const KnownValues known(config, files);
  const std::string who = stage_name(s.stage);
  if (s.stage == Stage::kMechanical || s.stage == Stage::kHydraulic) {
    s.mechanics.table_mass = known.get("table.mass", who);
    if (!(s.mechanics.table_mass > 0.0)) throw loc.error("/fixed", "table.mass must be > 0 [kg]");
  }
  if (s.stage == Stage::kHydraulic) {
    s.valve = {known.get("valve.natural_frequency", who), known.get("valve.damping_ratio", who),
               known.get("valve.delay", who)};
    s.mechanics.mount_stiffness = known.get("mount.stiffness", who);
    s.mechanics.mount_damping = known.get("mount.damping", who);
    s.mechanics.pushrod_stiffness = known.get("pushrod.stiffness", who);
    s.mechanics.pushrod_damping = known.get("pushrod.damping", who);
    linear::HydraulicParams<double>& h = s.hydraulic;
    h.piston_area = known.get("cylinder.piston_area", who);
    h.half_volume = known.get("cylinder.half_volume", who);
    h.leakage = known.get("cylinder.leakage_coefficient", who);
    h.nominal_pressure = known.get("cylinder.nominal_pressure", who);
    h.supply_pressure = known.get("supply.pressure", who);
    h.return_pressure = known.get("supply.return_pressure", who);
    if (!(h.piston_area > 0.0 && h.half_volume > 0.0 && h.leakage >= 0.0 && h.nominal_pressure > 0.0 &&
          h.supply_pressure > h.return_pressure && h.return_pressure >= 0.0))
      throw loc.error("/fixed", "known hydraulic values need piston_area > 0, half_volume > 0, leakage >= 0, "
                                "nominal_pressure > 0 and supply_pressure > return_pressure >= 0");
    if (!(s.valve.natural_frequency > 0.0 && s.valve.damping_ratio > 0.0 && s.valve.delay >= 0.0))
      throw loc.error("/fixed", "known valve values need natural frequency > 0, damping > 0, delay >= 0");
    s.upstream_covariance = known.covariance({"valve.natural_frequency", "valve.damping_ratio", "valve.delay",
                                              "mount.stiffness", "mount.damping", "pushrod.stiffness",
                                              "pushrod.damping"});
  }
  known.require_all_fixed_read(who);
  return s;
}

FrequencyFitOutcome run_frequency_fit(const FrequencyFitSetup& s) {
  FrequencyFitOutcome o;
  o.stage = s.stage;
  // Lines shown in the Bode plot: every line of the band, also those below the coherence
  // threshold (the plot's coherence panel shows which ones the fit left out).
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < s.measured.size(); ++k) {
    const double f = s.measured.frequency[k];
    if (f >= s.fit.minimum_frequency && f <= s.fit.maximum_frequency) shown.push_back(k);
  }
  auto model_on_lines = [&](auto response) {
    o.model.clear();
    for (std::size_t k : shown) o.model.push_back(response(2.0 * kPi * s.measured.frequency[k]));
  };

  if (s.stage == Stage::kValve) {
    const ValveSelection v = select_valve_model(s.measured, s.fit);
    o.ok = v.ok;
    o.reason = v.reason;
    if (!v.ok) return o;
    const ValveModelFit& f = v.chosen_fit();
    for (std::size_t i = 0; i < f.names.size(); ++i) o.parameters.push_back(row(f.names[i], f.start[i], f.value[i], f.sigma[i], true));
    if (f.model == ValveModel::kRealPolePair || f.model == ValveModel::kRealPolePairDelay) {
      // The eq. (17) form of the pair, for stages that read V(s) as wnv, zeta_v, D.
      const double p1 = f.value_of("valve.pole_1"), p2 = f.value_of("valve.pole_2");
      const double q1 = f.start[0], q2 = f.start[1];
      o.parameters.push_back(row("valve.natural_frequency", linear::real_pair_natural_frequency(q1, q2),
                                 linear::real_pair_natural_frequency(p1, p2), 0.0, false));
      o.parameters.push_back(row("valve.damping_ratio", linear::real_pair_damping_ratio(q1, q2),
                                 linear::real_pair_damping_ratio(p1, p2), 0.0, false));
      if (f.model == ValveModel::kRealPolePair) o.parameters.push_back(row("valve.delay", 0.0, 0.0, 0.0, false));
    }
    o.linear_cost = f.start_cost;
    o.refined_cost = f.cost;
    o.linear_error = f.start_error;
    o.refined_error = f.error;
    o.lines = f.lines;
    o.warnings = v.warnings;
    if (f.covariance_ok) o.correlation = correlation_json(f.names, f.covariance);
    o.valve_selection = v;
    json candidates = json::array();
    for (const auto& c : v.candidates) {
      json values = json::object(), sigmas = json::object();
      for (std::size_t i = 0; i < c.names.size(); ++i) {
        values[c.names[i]] = c.value[i];
        sigmas[c.names[i]] = c.sigma[i];
      }
      candidates.push_back(c.ok ? json{{"model", valve_model_name(c.model)}, {"formula", valve_model_formula(c.model)},
                                       {"parameters", values}, {"standard_errors", sigmas}, {"cost", c.cost},
                                       {"free_parameters", c.names.size()}, {"bic", c.criterion}}
                                : json{{"model", valve_model_name(c.model)}, {"failed", c.reason}});
    }
    o.stage_details = {{"linear_method", "delay scan with weighted least squares for e^{-jwD}/X = c0 + c1 jw - c2 w^2"},
                       {"valve_model", {{"chosen", valve_model_name(f.model)},
                                        {"formula", valve_model_formula(f.model)},
                                        {"dc_gain", s.fit.valve_free_gain ? "free" : "fixed at 1"},
                                        {"criterion", "BIC = chi^2 + k ln n, chi^2 = 2 cost"},
                                        {"residuals", v.residuals},
                                        {"why", v.why},
                                        {"candidates", candidates}}}};
    model_on_lines([&](double w) { return f.response(w); });
  } else if (s.stage == Stage::kMechanical) {
    const MechanicalFit f = fit_mechanical(s.measured, s.mechanics.table_mass, s.fit);
    o.ok = f.ok;
    o.reason = f.reason;
    if (!f.ok) return o;
    o.warnings = f.warnings;
    if (!f.refined_covariance.isZero())
      o.correlation = correlation_json({"mount.stiffness", "mount.damping", "pushrod.stiffness", "pushrod.damping"},
                                       f.refined_covariance);
    o.parameters = {
        row("mount.stiffness", f.linear.mount_stiffness, f.refined.mount_stiffness, f.refined_sigma.mount_stiffness, true),
        row("mount.damping", f.linear.mount_damping, f.refined.mount_damping, f.refined_sigma.mount_damping, true),
        row("pushrod.stiffness", f.linear.pushrod_stiffness, f.refined.pushrod_stiffness,
            f.refined_sigma.pushrod_stiffness, true),
        row("pushrod.damping", f.linear.pushrod_damping, f.refined.pushrod_damping, f.refined_sigma.pushrod_damping,
            true),
        row("table.mass", s.mechanics.table_mass, s.mechanics.table_mass, 0.0, false)};
    take_linear_and_refined(f, &o);
    o.stage_details = {{"linear_method", "(A15) iteratively reweighted least squares for a, b, c; (A12) assumed"},
                       {"a", f.coefficients.a}, {"a_sigma", f.coefficient_sigma.a},
                       {"b", f.coefficients.b}, {"b_sigma", f.coefficient_sigma.b},
                       {"c", f.coefficients.c}, {"c_sigma", f.coefficient_sigma.c}};
    model_on_lines([&](double w) { return to_std(linear::piston_acceleration_response(w, f.refined)); });
  } else {
    const bool chained = !s.upstream_covariance.isZero();
    const HydraulicFit f =
        fit_hydraulic(s.measured, s.valve, s.mechanics, s.hydraulic, s.fit, chained ? &s.upstream_covariance : nullptr);
    o.ok = f.ok;
    o.reason = f.reason;
    if (!f.ok) return o;
    o.warnings = f.warnings;
    if (!f.refined_covariance.isZero())
      o.correlation = correlation_json({"valve.flow_coefficient", "cylinder.bulk_modulus", "cylinder.bleed_coefficient"}, f.refined_covariance);
    o.parameters = {
        row("valve.flow_coefficient", f.linear.flow_coefficient, f.refined.flow_coefficient,
            f.refined_sigma.flow_coefficient, true),
        row("cylinder.bulk_modulus", f.linear.bulk_modulus, f.refined.bulk_modulus, f.refined_sigma.bulk_modulus, true),
        row("cylinder.bleed_coefficient", f.linear.bleed, f.refined.bleed, f.refined_sigma.bleed, true),
        derived("cylinder.hydraulic_stiffness", "N/m", "oil-column stiffness Kh = 2 B A^2 / V (A23)", f.linear.stiffness,
                f.refined.stiffness, f.refined_sigma.stiffness),
        derived("cylinder.series_damping", "N s/m", "series damping Ch = A^2 / (Cl + Cb/(2 sqrt(dP))) (A24)", f.linear.damping,
                f.refined.damping, f.refined_sigma.damping)};
    const std::pair<const char*, double> known[] = {
        {"valve.natural_frequency", s.valve.natural_frequency}, {"valve.damping_ratio", s.valve.damping_ratio},
        {"valve.delay", s.valve.delay},
        {"table.mass", s.mechanics.table_mass}, {"mount.stiffness", s.mechanics.mount_stiffness},
        {"mount.damping", s.mechanics.mount_damping}, {"pushrod.stiffness", s.mechanics.pushrod_stiffness},
        {"pushrod.damping", s.mechanics.pushrod_damping},
        {"cylinder.piston_area", s.hydraulic.piston_area}, {"cylinder.half_volume", s.hydraulic.half_volume},
        {"cylinder.leakage_coefficient", s.hydraulic.leakage}, {"cylinder.nominal_pressure", s.hydraulic.nominal_pressure},
        {"supply.pressure", s.hydraulic.supply_pressure}, {"supply.return_pressure", s.hydraulic.return_pressure}};
    for (const auto& [name, value] : known) o.parameters.push_back(row(name, value, value, 0.0, false));
    take_linear_and_refined(f, &o);
    o.stage_details = {{"linear_method", "(A38, sign corrected) iteratively reweighted least squares for g, d, e"},
                       {"g", f.coefficients.g}, {"g_sigma", f.coefficient_sigma.g},
                       {"d", f.coefficients.d}, {"d_sigma", f.coefficient_sigma.d},
                       {"e", f.coefficients.e}, {"e_sigma", f.coefficient_sigma.e}};
    // The standard errors with V(s) and F(s) taken as exact, and whether the upstream stages'
    // uncertainty is in the reported ones.
    o.stage_details["standard_errors_without_upstream"] = {{"valve.flow_coefficient", f.own_sigma.flow_coefficient},
                                                           {"cylinder.bulk_modulus", f.own_sigma.bulk_modulus},
                                                           {"cylinder.bleed_coefficient", f.own_sigma.bleed}};
    o.stage_details["upstream_uncertainty"] =
        f.upstream_included ? "included (delta method) from the standard errors of the valve and mechanics values"
                            : "none: the valve and mechanics values are exact (\"fixed\" or without standard errors)";
    linear::HydraulicParams<double> refined = s.hydraulic;
    refined.flow_coefficient = f.refined.flow_coefficient;
    refined.bulk_modulus = f.refined.bulk_modulus;
    refined.bleed = f.refined.bleed;
    const linear::ActuatorCoefficients<double> k = linear::actuator_coefficients(refined);
    model_on_lines([&](double w) {
      return to_std(linear::actuator_response(w, linear::valve_response(w, s.valve),
                                              linear::table_force_response(w, s.mechanics), k));
    });
  }
  for (std::size_t k : shown) {
    o.frequency.push_back(s.measured.frequency[k]);
    o.measured.push_back(s.measured.response[k]);
    if (s.measured.coherence.size() == s.measured.size()) o.coherence.push_back(s.measured.coherence[k]);
  }
  return o;
}

ParameterSet to_parameter_set(const FrequencyFitSetup& s, const FrequencyFitOutcome& o) {
  ParameterSet set;
  set.model = std::string("frequency_") + stage_name(s.stage);
  set.hydroid_version = HYDROID_VERSION;
  set.created = iso8601_utc_now();
  json linear_values = json::object(), refined_values = json::object();
  for (const auto& p : o.parameters) {
    Parameter out;
    out.name = p.name;
    out.value = p.refined;
    out.unit = p.unit;
    out.free = p.free;
    if (p.sigma > 0.0) out.standard_error = p.sigma;
    out.description = p.description;
    set.parameters.push_back(out);
    if (p.free || p.linear != p.refined) {
      linear_values[p.name] = p.linear;
      refined_values[p.name] = p.refined;
    }
  }
  set.correlation = o.correlation;
  set.datasets.push_back({s.experiment_path, s.sha256});
  for (const auto& f : s.parameter_files) set.datasets.push_back({f, sha256_of_file(f)});
  set.fit_configuration = s.configuration;
  json frf = {{"source", s.experiment_is_frf ? "frf_file" : "estimated"},
              {"output", s.output},
              {"input", s.input},
              {"lines", s.measured.size()}};
  if (!s.experiment_is_frf) {
    frf["reference"] = s.reference;
    frf["periodic"] = s.estimate.periodic;
    frf["window"] = window_name(s.estimate.window);
    frf["segment_length"] = s.estimate.segment_length;
    frf["segments"] = s.estimate.segments;
    frf["effective_averages"] = s.measured.averages;
    frf["sample_period"] = s.estimate.sample_period;
    const SegmentChoice& c = s.estimate.choice;
    frf["overlap"] = s.estimate.overlap;
    frf["segment_rule"] = c.automatic ? "automatic: " + c.rule : c.rule;
    frf["resolution_hz"] = c.resolution;
    frf["bias_1_percent_bandwidth_hz"] = c.bias_bandwidth;
    if (c.median_coherence >= 0.0) frf["median_coherence"] = c.median_coherence;
    if (c.random_error >= 0.0) frf["random_error"] = c.random_error;
  }
  set.fit_quality = {{"stage", stage_name(s.stage)},
                     {"fitted", what_is_fitted(s.stage)},
                     {"frf", frf},
                     {"band_hz", {s.fit.minimum_frequency, std::isfinite(s.fit.maximum_frequency)
                                                               ? json(s.fit.maximum_frequency)
                                                               : json("inf")}},
                     {"minimum_coherence", s.fit.minimum_coherence},
                     {"lines", o.lines},
                     {"linear", {{"parameters", linear_values}, {"cost", o.linear_cost}, {"error", error_json(o.linear_error)}}},
                     {"refined", {{"parameters", refined_values}, {"cost", o.refined_cost}, {"error", error_json(o.refined_error)}}},
                     {"details", o.stage_details},
                     {"warnings", o.warnings}};
  return set;
}

std::string format_frequency_fit_summary(const FrequencyFitSetup& s, const FrequencyFitOutcome& o) {
  std::string out;
  out += fmt::format("frequency fit, {} stage: {}\n", stage_name(s.stage), what_is_fitted(s.stage));
  for (const auto& n : s.notes) out += "  note: " + n + "\n";
  if (s.experiment_is_frf) {
    out += fmt::format("  FRF {} over {} read from {} ({} lines)\n", s.output, s.input, s.experiment_path,
                       s.measured.size());
  } else {
    out += fmt::format("  FRF {} over {}{} estimated from {}: {}, {} {} of {} samples, {:.4g} effective averages\n",
                       s.output, s.input, s.reference.empty() ? "" : " (reference " + s.reference + ")",
                       s.experiment_path,
                       s.estimate.periodic ? "periodic" : std::string("Welch H1, ") + window_name(s.estimate.window),
                       s.estimate.segments, s.estimate.periodic ? "periods" : "segments", s.estimate.segment_length,
                       s.measured.averages);
    if (!s.estimate.periodic)
      out += "  " + s.estimate.choice.describe(s.estimate.segments, s.estimate.overlap, s.measured.averages) + "\n";
  }
  out += fmt::format("  band {:g} .. {:g} Hz, coherence >= {:g}: {} lines fitted\n", s.fit.minimum_frequency,
                     s.fit.maximum_frequency, s.fit.minimum_coherence, o.lines);
  out += fmt::format("\n  {:<26} {:>14} {:>14} {:>12}  {}\n", "parameter", "linear LS", "refined", "1 sigma", "unit");
  for (const auto& p : o.parameters) {
    if (!p.free && p.linear == p.refined) continue;  // known values below
    out += fmt::format("  {:<26} {:>14.6g} {:>14.6g} {:>12} {}{}\n", p.name, p.linear, p.refined,
                       p.sigma > 0.0 ? fmt::format("{:.3g}", p.sigma) : std::string("-"), p.unit,
                       p.free ? "" : "  (derived)");
  }
  std::string no_sigma;
  for (const auto& p : o.parameters)
    if (p.free && !(p.sigma > 0.0)) no_sigma += (no_sigma.empty() ? "" : ", ") + p.name;
  if (!no_sigma.empty()) {
    out += "  1 sigma '-' (" + no_sigma +
           "): the covariance of the refinement could not be computed: the Jacobian is rank deficient at the "
           "estimate, so the fitted lines do not determine these parameters separately (widen the band, or fix "
           "one of them)\n";
  }
  bool any_known = false;
  for (const auto& p : o.parameters)
    if (!p.free && p.linear == p.refined) {
      if (!any_known) out += "  known:";
      out += fmt::format(" {} = {:.6g} {};", p.name, p.refined, p.unit);
      any_known = true;
    }
  if (any_known) out += "\n";
  if (o.stage_details.is_object() && o.stage_details.contains("upstream_uncertainty"))
    out += "  1 sigma: upstream uncertainty " + o.stage_details["upstream_uncertainty"].get<std::string>() + "\n";
  out += fmt::format("\n  {:<10} {:>14} {:>14} {:>14} {:>14} {:>12}\n", "model", "rms |H| [dB]", "max |H| [dB]",
                     "rms phase [deg]", "max phase [deg]", "cost");
  auto error_row = [&](const char* label, const ResponseError& e, double cost) {
    out += fmt::format("  {:<10} {:>14.4f} {:>14.4f} {:>14.3f} {:>14.3f} {:>12.5g}\n", label, e.rms_magnitude_db,
                       e.max_magnitude_db, e.rms_phase_deg, e.max_phase_deg, cost);
  };
  error_row("linear LS", o.linear_error, o.linear_cost);
  error_row("refined", o.refined_error, o.refined_cost);
  out += fmt::format("  (over the {} fitted lines; cost = 0.5 sum |(H_model - H)/(|H| sigma)|^2)\n", o.lines);
  if (o.valve_selection) out += format_valve_selection(*o.valve_selection);
  for (const auto& w : o.warnings) out += "  warning: " + w + "\n";
  return out;
}

}  // namespace hydroid::frequency
