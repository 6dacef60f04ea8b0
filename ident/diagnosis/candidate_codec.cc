#include "ident/diagnosis/candidate_codec.h"

#include <cstdint>
#include <stdexcept>

namespace hydroid::diagnosis {
namespace {

using nlohmann::json;

json optional_to_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::optional<double> optional_from_json(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

json effects_to_json(const EffectSet& effects) {
  json on = json::array();
  for (std::size_t i = 0; i < kEffectCount; ++i)
    if (effects.has(static_cast<Effect>(i))) on.push_back(i);
  return on;
}

EffectSet effects_from_json(const json& j) {
  EffectSet effects;
  for (const json& i : j) effects.set(static_cast<Effect>(i.get<int>()));
  return effects;
}

json parameter_set_to_json(const ParameterSet& set) {
  json parameters = json::array();
  for (const Parameter& p : set.parameters)
    parameters.push_back({{"name", p.name},
                          {"value", p.value},
                          {"unit", p.unit},
                          {"free", p.free},
                          {"standard_error", optional_to_json(p.standard_error)},
                          {"lower", optional_to_json(p.lower)},
                          {"upper", optional_to_json(p.upper)},
                          {"description", p.description}});
  json datasets = json::array();
  for (const DatasetReference& d : set.datasets) datasets.push_back({{"path", d.path}, {"sha256", d.sha256}});
  return {{"model", set.model},
          {"parameters", parameters},
          {"effects", set.effects},
          {"structure", set.structure},
          {"hydroid_version", set.hydroid_version},
          {"created", set.created},
          {"datasets", datasets},
          {"fit_configuration", set.fit_configuration},
          {"fit_quality", set.fit_quality},
          {"correlation", set.correlation},
          {"source_path", set.source_path}};
}

ParameterSet parameter_set_from_json(const json& j) {
  ParameterSet set;
  set.model = j.at("model").get<std::string>();
  for (const json& p : j.at("parameters")) {
    Parameter q;
    q.name = p.at("name").get<std::string>();
    q.value = p.at("value").get<double>();
    q.unit = p.at("unit").get<std::string>();
    q.free = p.at("free").get<bool>();
    q.standard_error = optional_from_json(p.at("standard_error"));
    q.lower = optional_from_json(p.at("lower"));
    q.upper = optional_from_json(p.at("upper"));
    q.description = p.at("description").get<std::string>();
    set.parameters.push_back(std::move(q));
  }
  set.effects = j.at("effects").get<std::map<std::string, bool>>();
  set.structure = j.at("structure").get<std::map<std::string, std::string>>();
  set.hydroid_version = j.at("hydroid_version").get<std::string>();
  set.created = j.at("created").get<std::string>();
  for (const json& d : j.at("datasets"))
    set.datasets.push_back({d.at("path").get<std::string>(), d.at("sha256").get<std::string>()});
  set.fit_configuration = j.at("fit_configuration");
  set.fit_quality = j.at("fit_quality");
  set.correlation = j.at("correlation");
  set.source_path = j.at("source_path").get<std::string>();
  return set;
}

json model_to_json(const ModelEvaluation& m) {
  json standard_error = json::array();
  for (const auto& se : m.standard_error) standard_error.push_back(optional_to_json(se));
  json validation = json::array();
  for (const SignalMetrics& q : m.validation)
    validation.push_back({{"experiment", q.experiment},
                          {"signal", q.signal},
                          {"unit", q.unit},
                          {"nrmse", q.nrmse},
                          {"fit_percent", q.fit_percent},
                          {"noise_nrmse", q.noise_nrmse},
                          {"mean_square", q.mean_square},
                          {"without_variance", q.without_variance}});
  json predictions = json::array();
  for (const Prediction& p : m.predictions)
    predictions.push_back({{"experiment", p.experiment},
                           {"signal", p.signal},
                           {"unit", p.unit},
                           {"t", p.t},
                           {"measured", p.measured},
                           {"predicted", p.predicted}});
  return {{"effects", effects_to_json(m.effects)},
          {"success", m.success},
          {"message", m.message},
          {"free", m.free},
          {"estimate", m.estimate},
          {"names", m.names},
          {"standard_error", standard_error},
          {"chi2", m.chi2},
          {"residuals", m.residuals},
          {"parameters", m.parameters},
          {"bic", m.bic},
          {"validation_mean_square", m.validation_mean_square},
          {"validation", validation},
          {"predictions", predictions},
          {"seconds", m.seconds},
          {"fit_cost", m.fit_cost},
          {"warnings", m.warnings},
          {"parameter_set", m.parameter_set ? parameter_set_to_json(*m.parameter_set) : json(nullptr)}};
}

ModelEvaluation model_from_json(const json& j) {
  ModelEvaluation m;
  m.effects = effects_from_json(j.at("effects"));
  m.success = j.at("success").get<bool>();
  m.message = j.at("message").get<std::string>();
  m.free = j.at("free").get<std::vector<std::string>>();
  m.estimate = j.at("estimate").get<std::vector<double>>();
  m.names = j.at("names").get<std::vector<std::string>>();
  for (const json& se : j.at("standard_error")) m.standard_error.push_back(optional_from_json(se));
  m.chi2 = j.at("chi2").get<double>();
  m.residuals = j.at("residuals").get<int>();
  m.parameters = j.at("parameters").get<int>();
  m.bic = j.at("bic").get<double>();
  m.validation_mean_square = j.at("validation_mean_square").get<double>();
  for (const json& q : j.at("validation")) {
    SignalMetrics s;
    s.experiment = q.at("experiment").get<std::string>();
    s.signal = q.at("signal").get<std::string>();
    s.unit = q.at("unit").get<std::string>();
    s.nrmse = q.at("nrmse").get<double>();
    s.fit_percent = q.at("fit_percent").get<double>();
    s.noise_nrmse = q.at("noise_nrmse").get<double>();
    s.mean_square = q.at("mean_square").get<double>();
    s.without_variance = q.at("without_variance").get<bool>();
    m.validation.push_back(std::move(s));
  }
  for (const json& p : j.at("predictions"))
    m.predictions.push_back({p.at("experiment").get<std::string>(), p.at("signal").get<std::string>(),
                             p.at("unit").get<std::string>(), p.at("t").get<std::vector<double>>(),
                             p.at("measured").get<std::vector<double>>(), p.at("predicted").get<std::vector<double>>()});
  m.seconds = j.at("seconds").get<double>();
  m.fit_cost = j.at("fit_cost").get<std::string>();
  m.warnings = j.at("warnings").get<std::vector<std::string>>();
  if (!j.at("parameter_set").is_null()) m.parameter_set = parameter_set_from_json(j.at("parameter_set"));
  return m;
}

json candidate_to_json(const CandidateResult& c) {
  json parameters = json::array();
  for (const EffectParameter& p : c.parameters)
    parameters.push_back({{"name", p.name},
                          {"unit", p.unit},
                          {"start", p.start},
                          {"value", p.value},
                          {"standard_error", optional_to_json(p.standard_error)},
                          {"vanishes_at_zero", p.vanishes_at_zero}});
  json restarts = json::array();
  for (const Restart& r : c.restarts)
    restarts.push_back({{"from", r.from}, {"starts", r.starts}, {"success", r.success}, {"delta_bic", r.delta_bic}});
  return {{"effect", static_cast<int>(c.effect)},
          {"diagnostic_score", c.diagnostic_score},
          {"model", model_to_json(c.model)},
          {"parameters", parameters},
          {"delta_bic", c.delta_bic},
          {"added_parameters", c.added_parameters},
          {"lr_statistic", c.lr_statistic},
          {"lr_p_value", c.lr_p_value},
          {"f_statistic", c.f_statistic},
          {"f_p_value", c.f_p_value},
          {"validation_gain", c.validation_gain},
          {"gap_closed", c.gap_closed},
          {"significant", c.significant},
          {"reason", c.reason},
          {"compensating", c.compensating},
          {"first_delta_bic", c.first_delta_bic},
          {"fit_stage", c.fit_stage},
          {"restarts", restarts}};
}

CandidateResult candidate_from_json(const json& j) {
  CandidateResult c;
  c.effect = static_cast<Effect>(j.at("effect").get<int>());
  c.diagnostic_score = j.at("diagnostic_score").get<double>();
  c.model = model_from_json(j.at("model"));
  for (const json& p : j.at("parameters")) {
    EffectParameter q;
    q.name = p.at("name").get<std::string>();
    q.unit = p.at("unit").get<std::string>();
    q.start = p.at("start").get<double>();
    q.value = p.at("value").get<double>();
    q.standard_error = optional_from_json(p.at("standard_error"));
    q.vanishes_at_zero = p.at("vanishes_at_zero").get<bool>();
    c.parameters.push_back(std::move(q));
  }
  c.delta_bic = j.at("delta_bic").get<double>();
  c.added_parameters = j.at("added_parameters").get<int>();
  c.lr_statistic = j.at("lr_statistic").get<double>();
  c.lr_p_value = j.at("lr_p_value").get<double>();
  c.f_statistic = j.at("f_statistic").get<double>();
  c.f_p_value = j.at("f_p_value").get<double>();
  c.validation_gain = j.at("validation_gain").get<double>();
  c.gap_closed = j.at("gap_closed").get<double>();
  c.significant = j.at("significant").get<bool>();
  c.reason = j.at("reason").get<std::string>();
  c.compensating = j.at("compensating").get<bool>();
  c.first_delta_bic = j.at("first_delta_bic").get<double>();
  c.fit_stage = j.at("fit_stage").get<std::string>();
  for (const json& r : j.at("restarts"))
    c.restarts.push_back({r.at("from").get<std::string>(), r.at("starts").get<std::map<std::string, double>>(),
                          r.at("success").get<bool>(), r.at("delta_bic").get<double>()});
  return c;
}

json diagnostics_to_json(const DiagnosticData& d) {
  return {{"experiment", d.experiment}, {"time", d.time},         {"residual", d.residual}, {"sigma", d.sigma},
          {"simulated", d.simulated},   {"command", d.command},   {"units", d.units}};
}

DiagnosticData diagnostics_from_json(const json& j) {
  DiagnosticData d;
  d.experiment = j.at("experiment").get<std::string>();
  d.time = j.at("time").get<std::vector<double>>();
  d.residual = j.at("residual").get<std::map<std::string, std::vector<double>>>();
  d.sigma = j.at("sigma").get<std::map<std::string, double>>();
  d.simulated = j.at("simulated").get<std::map<std::string, std::vector<double>>>();
  d.command = j.at("command").get<std::vector<double>>();
  d.units = j.at("units").get<std::map<std::string, std::string>>();
  return d;
}

}  // namespace

std::string encode_candidate(const CandidateOutcome& outcome) {
  json diagnostics = json::array();
  for (const DiagnosticData& d : outcome.diagnostics) diagnostics.push_back(diagnostics_to_json(d));
  const json j = {{"result", candidate_to_json(outcome.result)},
                  {"diagnostics", diagnostics},
                  {"progress_line", outcome.progress_line}};
  const std::vector<std::uint8_t> bytes = json::to_cbor(j);
  return std::string(bytes.begin(), bytes.end());
}

CandidateOutcome decode_candidate(const std::string& bytes) {
  try {
    const json j = json::from_cbor(bytes);
    CandidateOutcome outcome;
    outcome.result = candidate_from_json(j.at("result"));
    for (const json& d : j.at("diagnostics")) outcome.diagnostics.push_back(diagnostics_from_json(d));
    outcome.progress_line = j.at("progress_line").get<std::string>();
    return outcome;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("a candidate's outcome from another process does not decode: ") + e.what());
  }
}

}  // namespace hydroid::diagnosis
