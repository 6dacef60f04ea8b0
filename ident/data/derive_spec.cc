#include "ident/data/derive_spec.h"

#include <cmath>
#include <stdexcept>

#include "ident/core/json_document.h"
#include "ident/data/signal_filters.h"
#include "ident/data/units.h"

namespace hydroid {
namespace {

using nlohmann::json;

/// Form checks with located errors ("file:line:col: at /derive/2/filter/window: ...").
class SpecReader {
 public:
  SpecReader(const JsonDocument& locator, std::string origin) : loc_(locator), origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw loc_.error(pointer, origin_ + ": " + message);
  }
  SourceLocation at(const std::string& pointer) const { return loc_.at(pointer); }

  void keys(const json& j, const std::string& pointer, const std::vector<std::string>& allowed) const {
    if (!j.is_object()) fail(pointer, "expected an object, found " + std::string(j.type_name()));
    for (const auto& item : j.items()) {
      bool known = false;
      for (const auto& a : allowed) known = known || a == item.key();
      if (!known) {
        std::string list;
        for (const auto& a : allowed) list += " " + a;
        fail(json_pointer(pointer, item.key()), "unknown key \"" + item.key() + "\"; expected one of:" + list);
      }
    }
  }
  const json& required(const json& j, const std::string& pointer, const std::string& key,
                       const std::string& what) const {
    if (!j.contains(key)) fail(pointer, "missing \"" + key + "\" (" + what + ")");
    return j[key];
  }
  double number(const json& j, const std::string& pointer) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) fail(pointer, "expected a finite number, found " + j.dump());
    return j.get<double>();
  }
  /// Orders, windows and decimation factors: at most 1e6 (no record is longer than that is useful
  /// for, and the check keeps get<int> from overflowing).
  int integer(const json& j, const std::string& pointer, int min) const {
    constexpr double max = 1e6;
    if (!j.is_number_integer() || j.get<double>() < min || j.get<double>() > max)
      fail(pointer, "expected an integer from " + std::to_string(min) + " to 1000000, found " + j.dump());
    return j.get<int>();
  }
  std::string name(const json& j, const std::string& pointer) const {
    if (!j.is_string() || j.get<std::string>().empty()) fail(pointer, "expected a non-empty string (a signal name), found " + j.dump());
    return j.get<std::string>();
  }

 private:
  const JsonDocument& loc_;
  std::string origin_;
};

DerivativeFilter read_filter(const SpecReader& r, const json& j, const std::string& p, int derivative_order) {
  DerivativeFilter filter;
  filter.where = r.at(p);
  if (!j.is_object()) r.fail(p, "expected an object {\"type\": \"butterworth\" | \"savitzky_golay\", ...}");
  const std::string type = r.name(r.required(j, p, "type", "butterworth or savitzky_golay"), json_pointer(p, "type"));
  if (type == "butterworth") {
    r.keys(j, p, {"type", "order", "cutoff"});
    filter.type = DerivativeFilterType::butterworth;
    const std::string order_p = json_pointer(p, "order");
    filter.order = r.integer(r.required(j, p, "order", "Butterworth order of one pass, 1..8"), order_p, 1);
    if (filter.order > 8) r.fail(order_p, "Butterworth order must be 1..8, found " + std::to_string(filter.order));
    filter.cutoff_where = r.at(json_pointer(p, "cutoff"));
    filter.cutoff = r.number(r.required(j, p, "cutoff", "-3 dB frequency of the zero-phase filter [Hz]"),
                             json_pointer(p, "cutoff"));
    if (!(filter.cutoff > 0.0)) r.fail(json_pointer(p, "cutoff"), "the cut-off must be > 0 Hz");
  } else if (type == "savitzky_golay") {
    r.keys(j, p, {"type", "window", "order"});
    filter.type = DerivativeFilterType::savitzky_golay;
    filter.window = r.integer(r.required(j, p, "window", "odd number of samples"), json_pointer(p, "window"), 1);
    filter.order = r.integer(r.required(j, p, "order", "polynomial order below the window"), json_pointer(p, "order"), 0);
    try {
      (void)savitzky_golay_weights(filter.window, filter.order, derivative_order, 1.0);
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      const bool window_fault = message.find("window must") != std::string::npos;
      r.fail(json_pointer(p, window_fault ? "window" : "order"), message);
    }
  } else {
    r.fail(json_pointer(p, "type"), "unknown filter type \"" + type + "\"; expected butterworth or savitzky_golay");
  }
  return filter;
}

DeriveEntry read_entry(const SpecReader& r, const json& j, const std::string& p, const std::string& origin) {
  DeriveEntry e;
  e.where = r.at(p);
  e.origin = origin;
  r.keys(j, p, {"name", "gain", "sum", "difference", "derivative", "filter", "unit"});
  e.name = r.name(r.required(j, p, "name", "the new signal's name"), json_pointer(p, "name"));
  if (e.name == "t") r.fail(json_pointer(p, "name"), "\"t\" is the time; a derived signal needs another name");

  int kinds = 0;
  for (const char* k : {"gain", "sum", "difference", "derivative"}) kinds += j.contains(k) ? 1 : 0;
  if (kinds != 1) {
    r.fail(p, "expected exactly one of \"gain\", \"sum\", \"difference\", \"derivative\", found " + std::to_string(kinds));
  }
  auto operand = [&](const json& value, const std::string& pointer) {
    e.operands.push_back(r.name(value, pointer));
    e.operand_where.push_back(r.at(pointer));
  };
  if (j.contains("gain")) {
    e.kind = DeriveKind::gain;
    const std::string g = json_pointer(p, "gain");
    r.keys(j["gain"], g, {"of", "factor", "offset"});
    operand(r.required(j["gain"], g, "of", "the signal to scale"), json_pointer(g, "of"));
    if (j["gain"].contains("factor")) e.factor = r.number(j["gain"]["factor"], json_pointer(g, "factor"));
    if (j["gain"].contains("offset")) e.offset = r.number(j["gain"]["offset"], json_pointer(g, "offset"));
  } else if (j.contains("sum") || j.contains("difference")) {
    const bool sum = j.contains("sum");
    e.kind = sum ? DeriveKind::sum : DeriveKind::difference;
    const std::string key = sum ? "sum" : "difference";
    const std::string s = json_pointer(p, key);
    const json& list = j[key];
    if (!list.is_array() || list.size() < 2 || (!sum && list.size() != 2)) {
      r.fail(s, sum ? "expected a list of two or more signal names, e.g. [\"pA\", \"pB\"]"
                    : "expected two signal names [\"pA\", \"pB\"] (pA - pB)");
    }
    for (std::size_t i = 0; i < list.size(); ++i) operand(list[i], json_pointer(s, i));
  } else {
    e.kind = DeriveKind::derivative;
    const std::string d = json_pointer(p, "derivative");
    r.keys(j["derivative"], d, {"of", "order"});
    operand(r.required(j["derivative"], d, "of", "the signal to differentiate"), json_pointer(d, "of"));
    e.derivative_order = r.integer(r.required(j["derivative"], d, "order", "1 = first derivative, 2 = second, ..."),
                                   json_pointer(d, "order"), 0);
    if (!j.contains("filter")) {
      r.fail(p, "a derivative needs a \"filter\": {\"type\": \"butterworth\", \"order\": 4, \"cutoff\": HZ} or "
                "{\"type\": \"savitzky_golay\", \"window\": ODD, \"order\": N} (raw differences amplify noise)");
    }
    e.filter = read_filter(r, j["filter"], json_pointer(p, "filter"), e.derivative_order);
  }
  if (j.contains("filter") && e.kind != DeriveKind::derivative) {
    r.fail(json_pointer(p, "filter"), "\"filter\" belongs to a derivative (use \"derivative\": {\"of\": ..., "
                                      "\"order\": 0} to only filter a signal)");
  }
  if (j.contains("unit")) {
    const std::string u = json_pointer(p, "unit");
    if (e.kind != DeriveKind::gain) {
      r.fail(u, "\"unit\" is given for a gain only; a sum, difference or derivative has its operands' unit");
    }
    e.unit = r.name(j["unit"], u);
    e.unit_where = r.at(u);
    if (find_unit(e.unit) == nullptr) r.fail(u, "unknown unit '" + e.unit + "'; known units: " + known_unit_names());
  }
  return e;
}

}  // namespace

bool is_signal_processing_key(const std::string& key) {
  return key == "resample" || key == "derive" || key == "decimate";
}

SignalProcessing parse_signal_processing(const json& entry, const std::string& pointer,
                                         const JsonDocument& locator, const std::string& origin) {
  const SpecReader r(locator, origin);
  SignalProcessing out;
  if (entry.contains("resample")) {
    const std::string p = json_pointer(pointer, "resample");
    r.keys(entry["resample"], p, {"tolerance"});
    const std::string tp = json_pointer(p, "tolerance");
    out.resample = true;
    out.resample_where = r.at(p);
    out.resample_tolerance =
        r.number(r.required(entry["resample"], p, "tolerance", "largest step deviation from the median step, relative"), tp);
    if (!(out.resample_tolerance > 0.0) || !(out.resample_tolerance < 0.5)) {
      r.fail(tp, "expected a relative tolerance > 0 and < 0.5 (0.05 = steps within 5 % of the median step)");
    }
  }
  if (entry.contains("derive")) {
    const std::string p = json_pointer(pointer, "derive");
    const json& list = entry["derive"];
    if (!list.is_array()) r.fail(p, "expected a list of derived signals [{\"name\": ..., ...}, ...]");
    for (std::size_t i = 0; i < list.size(); ++i) {
      out.derive.push_back(read_entry(r, list[i], json_pointer(p, i), origin));
    }
  }
  if (entry.contains("decimate")) {
    const std::string p = json_pointer(pointer, "decimate");
    out.decimate = r.integer(entry["decimate"], p, 1);
    out.decimate_where = r.at(p);
  }
  return out;
}

}  // namespace hydroid
