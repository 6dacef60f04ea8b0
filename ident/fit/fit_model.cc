#include "ident/fit/fit_model.h"

#include <algorithm>
#include <cctype>

#include "ident/core/nearest_name.h"
#include "ident/fit/chamber_pressure_fit.h"
#include "ident/fit/friction_fit.h"
#include "ident/fit/valve_dynamics_fit.h"
#include "ident/fit/valve_flow_fit.h"
#include "ident/system_fit/system_fit.h"

namespace hydroid::fit {

FitParameter from_info(const ParameterInfo& info, bool default_free, const std::string& rename) {
  return FitParameter{rename.empty() ? info.name : rename, info.symbol, info.unit, info.default_value, info.lower,
                      info.upper, info.scale, info.description, default_free};
}

std::vector<std::pair<std::string, std::string>> fit_model_names() {
  return {
      {"friction_force_balance", "Stribeck friction (symmetric/asymmetric) from F_h - m a - F_load against v"},
      {"nominal_flow", "nominal flows Qn of the 4/3 valve paths from port flows qA, qB against pressures"},
      {"valve_dynamics", "spool natural frequency, damping, delay (profiled), slew limit from x against u"},
      {"chamber_pressure", "bulk modulus, leakage Cl, bleed Cb, valve null leakage from chamber-pressure time data"},
      {"opening_table", "monotone relative-opening table of one valve path from flow against spool position"},
      {"system", "whole system (boom, actuator) by simulation error: any declared parameters free (ident/system_fit)"},
      {"frequency", "appendix stage (valve V(s), mechanics, hydraulics) fitted to an FRF (ident/frequency/frequency_fit.h)"},
  };
}

std::unique_ptr<FitModel> make_fit_model(const std::string& name, const nlohmann::json& options,
                                         const JsonDocument& locator, const std::string& name_pointer,
                                         const std::string& options_pointer) {
  if (name == "friction_force_balance") return make_friction_force_balance(options, locator, options_pointer);
  if (name == "nominal_flow") return make_nominal_flow_model(options, locator, options_pointer);
  if (name == "valve_dynamics") return make_valve_dynamics_model(options, locator, options_pointer);
  if (name == "chamber_pressure") return make_chamber_pressure_model(options, locator, options_pointer);
  if (name == "opening_table") return make_opening_table_model(options, locator, options_pointer);
  if (name == "system") {
    const system_fit::SystemFitOptions o = system_fit::parse_system_fit_options(options, locator, options_pointer);
    const system_fit::SystemFitEntry* entry = system_fit::find_system_fit(o.system);
    if (entry == nullptr)
      throw locator.error(options_pointer + "/system", "unknown system \"" + o.system +
                                                           "\" for a system fit; registered: " +
                                                           system_fit::registered_system_fit_names());
    return entry->make_model(o);
  }
  if (name == "frequency")
    throw locator.error(name_pointer, "\"frequency\" is fitted to FRFs by ident/frequency/frequency_fit.h "
                                      "(hydroid fit dispatches it), not by the time-domain engine");
  std::vector<std::string> names;
  std::string list;
  for (const auto& [n, d] : fit_model_names()) {
    (void)d;
    names.push_back(n);
    list += " " + n;
  }
  const std::string near = nearest_name(name, names);
  throw locator.error(name_pointer, "unknown model \"" + name + "\"" +
                                        (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; known:" + list);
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
