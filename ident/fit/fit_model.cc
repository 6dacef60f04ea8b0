#include "ident/fit/fit_model.h"

#include "ident/fit/fit_kind.h"

namespace hydroid::fit {

FitParameter from_info(const ParameterInfo& info, bool default_free, const std::string& rename) {
  return FitParameter{rename.empty() ? info.name : rename, info.symbol, info.unit, info.default_value, info.lower,
                      info.upper, info.scale, info.description, default_free};
}

FitParameter component_parameter(const std::string& component, const ParameterInfo& info, bool default_free,
                                 const std::string& field) {
  return from_info(info, default_free, component + "." + (field.empty() ? std::string(info.name) : field));
}

std::vector<std::pair<std::string, std::string>> fit_model_names() {
  std::vector<std::pair<std::string, std::string>> names;
  for (const FitKind* kind : registered_fit_kinds()) names.emplace_back(kind->name, kind->description);
  return names;
}

std::unique_ptr<FitModel> make_fit_model(const std::string& name, const nlohmann::json& options,
                                         const JsonDocument& locator, const std::string& name_pointer,
                                         const std::string& options_pointer) {
  const FitKind& kind = fit_kind(name, locator, name_pointer);
  if (kind.make_model == nullptr) throw locator.error(name_pointer, kind.not_an_engine_model);
  return kind.make_model(options, locator, options_pointer);
}

std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (x[1] - x[0]) / (t[1] - t[0]);
  d[n - 1] = (x[n - 1] - x[n - 2]) / (t[n - 1] - t[n - 2]);
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1]);
  return d;
}

}  // namespace hydroid::fit
