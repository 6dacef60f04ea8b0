#pragma once
// What a system declares about itself: its states, inputs, outputs, parameters, effect switches and
// modes, all by name (STYLE §10; Drake's port and state declarations). Simulation, fitting, CSV
// mapping and parameter files read these declarations; nothing outside the system uses a magic index.
//
// Names are public interface:
//   - inputs and outputs use the data contract's standard signal names (u, pS, pT, theta_ref; y, v, a,
//     pA, pB, F, qA, qB, theta, x, ...), so a CSV column maps to a system port by name;
//   - parameters are namespaced "component.parameter" ("valve.natural_frequency", "load.mass");
//   - effects are the fixed list in `Effect` below (transport_delay, coulomb_friction, ...), each
//     system listing the subset it supports together with the parameters that belong to each.
//
// The flat parameter array a system's members receive is in `parameters` order; the state array in
// `states` order; inputs and outputs likewise. Look indices up once (in the system's constructor or
// with a static table) with the *_index() functions, which throw std::out_of_range listing the known
// names. Those throws are programmer errors (a name in code); names that come from files are checked
// by ident/simulation (which turns them into hydroid::InputError with the file's location).
//
// See models/system/system.h for the system concept that uses a declaration.

#include <array>
#include <bitset>
#include <cstddef>
#include <deque>
#include <initializer_list>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/core/parameter_fields.h"

namespace hydroid {

// ---------------------------------------------------------------------------------------------
// Declarations
// ---------------------------------------------------------------------------------------------

/// A name that lives as long as the program, for parameter rows whose names are composed when a
/// system's (static) declaration is built: ParameterInfo holds a const char*.
inline const char* persistent_name(const std::string& name) {
  static std::mutex guard;  // two systems' declarations may be built on two threads at once
  static std::deque<std::string> store;
  const std::lock_guard<std::mutex> lock(guard);
  store.push_back(name);
  return store.back().c_str();
}

/// A component table's row under the name the system gives it ("valve." + the row's field name).
inline ParameterInfo renamed(const ParameterInfo& row, const std::string& name) {
  ParameterInfo out = row;
  out.name = persistent_name(name);
  return out;
}

/// One continuous state of a system.
struct StateInfo {
  std::string name;         ///< e.g. "pA", "valve.spool_position", "load.velocity"
  std::string unit;         ///< SI unit, e.g. "Pa"
  double scale = 1.0;       ///< typical magnitude (> 0, SI): integrator error scaling and the divergence guard
  std::string description;  ///< one line for --help and reports
};

/// One input or output port: a signal with a standard name.
struct PortInfo {
  std::string name;         ///< data contract name: "u", "pS", "theta_ref", "y", "pA", ...
  std::string unit;         ///< SI unit
  std::string description;  ///< one line
};

/// The effect switches of the toolkit. A system supports a subset; which ones are on is fixed when
/// the system is constructed (EffectSet). Their spelling (effect_name) is what parameter files,
/// generate specs and fit configurations use.
enum class Effect : int {
  transport_delay,       ///< a delay D on the command input(s): u(t - D)
  slew_rate_limit,       ///< rate limit of the valve spool / command
  valve_overlap,         ///< spool overlap (dead band) around null
  valve_null_leakage,    ///< leakage flow through the closed valve at null
  pressure_losses,       ///< pressure drops in lines/hoses
  internal_leakage,      ///< leakage across the piston, chamber A <-> B
  cross_port_bleed,      ///< deliberate bleed orifice between the ports
  coulomb_friction,      ///< constant-magnitude friction force, smooth sign
  stribeck_friction,     ///< velocity-weakening friction at low speed
  viscous_friction,      ///< friction force proportional to velocity
  hose_compliance,       ///< hose volume/expansion adding to oil compliance
  mount_compliance,      ///< compliance of the actuator mounting / structure
  supply_pressure_drop,  ///< supply pressure falling with flow (pump/accumulator/line)
};
constexpr std::size_t kEffectCount = 13;
static_assert(static_cast<std::size_t>(Effect::supply_pressure_drop) + 1 == kEffectCount, "kEffectCount");

/// The spelling used in files ("transport_delay", ...).
inline const char* effect_name(Effect effect);
/// The effect with this spelling, or nullopt.
inline std::optional<Effect> effect_from_name(const std::string& name);
/// "transport_delay, slew_rate_limit, ..." (every effect), for messages.
inline std::string all_effect_names();

/// An effect a system supports, and the parameters that only matter when it is on.
struct EffectInfo {
  Effect effect;
  std::vector<std::string> parameters;  ///< names from SystemDeclaration::parameters
  std::string description;              ///< how this system models it, one line (cite the equation)
  /// Those of `parameters` that set the frequency of a resonance the effect adds (a stiffness, a
  /// mass, a modulus; not a damping). A fit of such a parameter can stop in the wrong alignment of
  /// the model's oscillation with the data's, which shows as one of these ending on a bound.
  std::vector<std::string> frequency_parameters = {};
};

/// An operating mode, e.g. "open_loop" (valve command u is an input) or "closed_loop" (the
/// controller computes u from theta_ref). A system without modes has one implicit mode that reads
/// every declared input.
struct ModeInfo {
  std::string name;                 ///< "open_loop", "closed_loop", ...
  std::vector<std::string> inputs;  ///< the declared inputs this mode reads (the others may be absent)
  std::string description;
};

/// A structural choice of a system other than its mode, fixed at construction like the effects
/// (e.g. the boom's "opening_interpolation": "monotone_cubic" | "linear"). Its name is the key
/// configurations, generate specs and parameter files ("structure") use.
struct StructureOption {
  std::string name;                  ///< e.g. "opening_interpolation"
  std::vector<std::string> choices;  ///< the first is the default
  std::string description;           ///< one line
};

/// Chosen structure options: option name -> choice; an option not named takes its default.
using StructureChoices = std::map<std::string, std::string>;

struct SystemDeclaration {
  std::string name;          ///< registry name: "boom", "actuator", "table"
  std::string description;   ///< one line
  std::vector<StateInfo> states;
  std::vector<PortInfo> inputs;
  std::vector<PortInfo> outputs;
  std::vector<ParameterInfo> parameters;  ///< the flat parameter array's order
  std::vector<EffectInfo> effects;        ///< supported effects
  std::vector<ModeInfo> modes;            ///< empty = one mode reading every input; else the first is the default
  std::vector<StructureOption> structure; ///< structural options (empty = none)

  // Index lookups: throw std::out_of_range("system 'boom' has no state 'pX'; known states: pA, pB, ...").
  std::size_t state_index(const std::string& name) const;
  std::size_t input_index(const std::string& name) const;
  std::size_t output_index(const std::string& name) const;
  std::size_t parameter_index(const std::string& name) const;
  // Same, as nullopt when absent.
  std::optional<std::size_t> find_state(const std::string& name) const;
  std::optional<std::size_t> find_input(const std::string& name) const;
  std::optional<std::size_t> find_output(const std::string& name) const;
  std::optional<std::size_t> find_parameter(const std::string& name) const;

  bool supports(Effect effect) const;
  const EffectInfo* effect_info(Effect effect) const;
  /// The mode's entry; "" = the default mode. Throws std::out_of_range listing the known modes.
  /// For a system without modes, returns a synthesised mode "default" reading every input.
  ModeInfo mode(const std::string& name) const;

  /// The option's entry, or nullptr.
  const StructureOption* structure_option(const std::string& name) const;
  /// The choice `choices` makes for option `name` (its default when not named). Throws
  /// std::out_of_range for an undeclared option or a choice it does not offer (callers check user
  /// input first: structure_problem).
  std::string structure_choice(const StructureChoices& choices, const std::string& name) const;
  /// Every declared option with its choice (defaults filled in): what a parameter file records.
  StructureChoices resolved_structure(const StructureChoices& choices) const;
  /// "" when every named option is declared and offers the named choice; else the first problem.
  std::string structure_problem(const StructureChoices& choices) const;

  /// Comma-separated names, for messages: "pA, pB, y, v".
  std::string state_names() const;
  std::string input_names() const;
  std::string output_names() const;
  std::string parameter_names() const;
  std::string effect_names() const;  ///< supported effects
  std::string mode_names() const;

  /// Consistency of the declaration itself (unique names, effect parameters declared, mode inputs
  /// declared, scales > 0, defaults inside bounds). Returns "" when consistent, else the problem.
  /// Every system's test should EXPECT_EQ(S::declaration().Validate(), "").
  std::string Validate() const;
};

/// A component's table rows under the system's names "prefix.field" (models/core/parameter_fields.h).
template <std::size_t N>
void declare_component(std::vector<ParameterInfo>* rows, const std::string& prefix, const ParameterInfo (&table)[N]) {
  for (const ParameterInfo& row : table) rows->push_back(renamed(row, prefix + "." + row.name));
}

/// Where each of a component's fields sits in the declaration's parameters ("prefix.field"), for
/// params_from_vector. Throws std::out_of_range for an undeclared one (a programmer error).
template <typename Params, typename T, std::size_t N>
std::array<std::size_t, N> component_parameter_indices(const SystemDeclaration& d, const std::string& prefix,
                                                        const ParameterFields<Params, T, N>& fields) {
  std::array<std::size_t, N> index{};
  for (std::size_t i = 0; i < N; ++i) index[i] = d.parameter_index(prefix + "." + fields[i].name);
  return index;
}

/// Which effects are on. Fixed when a system is constructed; systems test it with has().
class EffectSet {
 public:
  EffectSet() = default;
  EffectSet(std::initializer_list<Effect> on) {
    for (Effect e : on) set(e);
  }
  bool has(Effect effect) const { return bits_.test(static_cast<std::size_t>(effect)); }
  EffectSet& set(Effect effect, bool on = true) {
    bits_.set(static_cast<std::size_t>(effect), on);
    return *this;
  }
  bool empty() const { return bits_.none(); }
  /// Names of the effects that are on, in enum order.
  std::vector<std::string> names() const;
  /// "" if every effect that is on is supported by `declaration`, else a message naming the
  /// unsupported ones and listing the supported ones.
  std::string unsupported_by(const SystemDeclaration& declaration) const;

  bool operator==(const EffectSet& other) const { return bits_ == other.bits_; }
  bool operator!=(const EffectSet& other) const { return bits_ != other.bits_; }

 private:
  std::bitset<kEffectCount> bits_;
};

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

namespace system_detail {

inline const char* const* effect_spellings() {
  static const char* const names[kEffectCount] = {
      "transport_delay",  "slew_rate_limit",   "valve_overlap",    "valve_null_leakage", "pressure_losses",
      "internal_leakage", "cross_port_bleed",  "coulomb_friction", "stribeck_friction",  "viscous_friction",
      "hose_compliance",  "mount_compliance",  "supply_pressure_drop"};
  return names;
}

template <typename Rows, typename Name>
std::string join_names(const Rows& rows, Name name) {
  std::string out;
  for (const auto& row : rows) {
    if (!out.empty()) out += ", ";
    out += name(row);
  }
  return out.empty() ? std::string("(none)") : out;
}

template <typename Rows, typename Name>
std::optional<std::size_t> find_by_name(const Rows& rows, const std::string& wanted, Name name) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (wanted == name(rows[i])) return i;
  }
  return std::nullopt;
}

inline std::size_t require_index(std::optional<std::size_t> index, const std::string& system, const char* kind,
                                 const std::string& wanted, const std::string& known) {
  if (!index) {
    throw std::out_of_range("system '" + system + "' has no " + kind + " '" + wanted + "'; known " + kind +
                            "s: " + known);
  }
  return *index;
}

inline std::string port_name(const PortInfo& p) { return p.name; }
inline std::string state_name(const StateInfo& s) { return s.name; }
inline std::string parameter_name(const ParameterInfo& p) { return p.name; }

}  // namespace system_detail

inline const char* effect_name(Effect effect) {
  return system_detail::effect_spellings()[static_cast<std::size_t>(effect)];
}

inline std::optional<Effect> effect_from_name(const std::string& name) {
  for (std::size_t i = 0; i < kEffectCount; ++i) {
    if (name == system_detail::effect_spellings()[i]) return static_cast<Effect>(i);
  }
  return std::nullopt;
}

inline std::string all_effect_names() {
  std::string out;
  for (std::size_t i = 0; i < kEffectCount; ++i) {
    if (i > 0) out += ", ";
    out += system_detail::effect_spellings()[i];
  }
  return out;
}

inline std::optional<std::size_t> SystemDeclaration::find_state(const std::string& n) const {
  return system_detail::find_by_name(states, n, system_detail::state_name);
}
inline std::optional<std::size_t> SystemDeclaration::find_input(const std::string& n) const {
  return system_detail::find_by_name(inputs, n, system_detail::port_name);
}
inline std::optional<std::size_t> SystemDeclaration::find_output(const std::string& n) const {
  return system_detail::find_by_name(outputs, n, system_detail::port_name);
}
inline std::optional<std::size_t> SystemDeclaration::find_parameter(const std::string& n) const {
  return system_detail::find_by_name(parameters, n, system_detail::parameter_name);
}
inline std::size_t SystemDeclaration::state_index(const std::string& n) const {
  return system_detail::require_index(find_state(n), name, "state", n, state_names());
}
inline std::size_t SystemDeclaration::input_index(const std::string& n) const {
  return system_detail::require_index(find_input(n), name, "input", n, input_names());
}
inline std::size_t SystemDeclaration::output_index(const std::string& n) const {
  return system_detail::require_index(find_output(n), name, "output", n, output_names());
}
inline std::size_t SystemDeclaration::parameter_index(const std::string& n) const {
  return system_detail::require_index(find_parameter(n), name, "parameter", n, parameter_names());
}

inline std::string SystemDeclaration::state_names() const {
  return system_detail::join_names(states, system_detail::state_name);
}
inline std::string SystemDeclaration::input_names() const {
  return system_detail::join_names(inputs, system_detail::port_name);
}
inline std::string SystemDeclaration::output_names() const {
  return system_detail::join_names(outputs, system_detail::port_name);
}
inline std::string SystemDeclaration::parameter_names() const {
  return system_detail::join_names(parameters, system_detail::parameter_name);
}
inline std::string SystemDeclaration::effect_names() const {
  return system_detail::join_names(effects, [](const EffectInfo& e) { return std::string(effect_name(e.effect)); });
}
inline std::string SystemDeclaration::mode_names() const {
  if (modes.empty()) return "default";
  return system_detail::join_names(modes, [](const ModeInfo& m) { return m.name; });
}

inline bool SystemDeclaration::supports(Effect effect) const { return effect_info(effect) != nullptr; }

inline const EffectInfo* SystemDeclaration::effect_info(Effect effect) const {
  for (const auto& e : effects) {
    if (e.effect == effect) return &e;
  }
  return nullptr;
}

inline ModeInfo SystemDeclaration::mode(const std::string& wanted) const {
  if (modes.empty()) {
    if (!wanted.empty() && wanted != "default") {
      throw std::out_of_range("system '" + name + "' has no mode '" + wanted + "'; known modes: default");
    }
    ModeInfo all{"default", {}, "reads every declared input"};
    for (const auto& in : inputs) all.inputs.push_back(in.name);
    return all;
  }
  if (wanted.empty()) return modes.front();
  for (const auto& m : modes) {
    if (m.name == wanted) return m;
  }
  throw std::out_of_range("system '" + name + "' has no mode '" + wanted + "'; known modes: " + mode_names());
}

inline const StructureOption* SystemDeclaration::structure_option(const std::string& wanted) const {
  for (const auto& o : structure) {
    if (o.name == wanted) return &o;
  }
  return nullptr;
}

inline std::string SystemDeclaration::structure_problem(const StructureChoices& choices) const {
  for (const auto& [option, choice] : choices) {
    const StructureOption* o = structure_option(option);
    if (o == nullptr) {
      std::string known;
      for (const auto& d : structure) known += (known.empty() ? "" : ", ") + d.name;
      return "system '" + name + "' has no structure option '" + option + "'; its options: " +
             (known.empty() ? std::string("(none)") : known);
    }
    bool offered = false;
    std::string list;
    for (const auto& c : o->choices) {
      offered = offered || c == choice;
      list += (list.empty() ? "" : ", ") + c;
    }
    if (!offered) return "system '" + name + "': " + option + " '" + choice + "' is not one of: " + list;
  }
  return "";
}

inline std::string SystemDeclaration::structure_choice(const StructureChoices& choices, const std::string& option) const {
  const StructureOption* o = structure_option(option);
  if (o == nullptr) throw std::out_of_range("system '" + name + "' has no structure option '" + option + "'");
  const auto it = choices.find(option);
  if (it == choices.end()) return o->choices.front();
  if (const std::string bad = structure_problem({*it}); !bad.empty()) throw std::out_of_range(bad);
  return it->second;
}

inline StructureChoices SystemDeclaration::resolved_structure(const StructureChoices& choices) const {
  StructureChoices out;
  for (const auto& o : structure) out[o.name] = structure_choice(choices, o.name);
  return out;
}

inline std::string SystemDeclaration::Validate() const {
  auto duplicate = [](const auto& rows, auto get) -> std::string {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      for (std::size_t j = i + 1; j < rows.size(); ++j) {
        if (std::string(get(rows[i])) == std::string(get(rows[j]))) return get(rows[i]);
      }
    }
    return "";
  };
  const std::string prefix = "system '" + name + "': ";
  if (name.empty()) return "system declaration without a name";
  if (auto d = duplicate(states, system_detail::state_name); !d.empty()) return prefix + "duplicate state " + d;
  if (auto d = duplicate(inputs, system_detail::port_name); !d.empty()) return prefix + "duplicate input " + d;
  if (auto d = duplicate(outputs, system_detail::port_name); !d.empty()) return prefix + "duplicate output " + d;
  if (auto d = duplicate(parameters, system_detail::parameter_name); !d.empty())
    return prefix + "duplicate parameter " + d;
  for (const auto& s : states) {
    if (!(s.scale > 0.0)) return prefix + "state " + s.name + " needs a scale > 0";
  }
  for (const auto& p : parameters) {
    const std::string n = p.name;
    if (!(p.lower <= p.default_value && p.default_value <= p.upper))
      return prefix + "parameter " + n + " default outside [lower, upper]";
    if (!(p.scale > 0.0)) return prefix + "parameter " + n + " needs a scale > 0";
  }
  for (std::size_t i = 0; i < effects.size(); ++i) {
    for (std::size_t j = i + 1; j < effects.size(); ++j) {
      if (effects[i].effect == effects[j].effect)
        return prefix + "effect " + effect_name(effects[i].effect) + " declared twice";
    }
    for (const auto& p : effects[i].parameters) {
      if (!find_parameter(p))
        return prefix + "effect " + effect_name(effects[i].effect) + " names undeclared parameter " + p;
    }
  }
  for (const auto& m : modes) {
    for (const auto& in : m.inputs) {
      if (!find_input(in)) return prefix + "mode " + m.name + " reads undeclared input " + in;
    }
  }
  if (auto d = duplicate(structure, [](const StructureOption& o) { return o.name; }); !d.empty())
    return prefix + "duplicate structure option " + d;
  for (const auto& o : structure) {
    if (o.choices.empty()) return prefix + "structure option " + o.name + " offers no choice";
  }
  return "";
}

inline std::vector<std::string> EffectSet::names() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < kEffectCount; ++i) {
    if (bits_.test(i)) out.emplace_back(system_detail::effect_spellings()[i]);
  }
  return out;
}

inline std::string EffectSet::unsupported_by(const SystemDeclaration& declaration) const {
  std::string bad;
  for (std::size_t i = 0; i < kEffectCount; ++i) {
    if (bits_.test(i) && !declaration.supports(static_cast<Effect>(i))) {
      if (!bad.empty()) bad += ", ";
      bad += system_detail::effect_spellings()[i];
    }
  }
  if (bad.empty()) return "";
  return "system '" + declaration.name + "' does not support effect(s) " + bad +
         "; supported effects: " + declaration.effect_names();
}

}  // namespace hydroid
