#include "ident/export/export.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "ident/core/input_error.h"
#include "ident/params/unit_string.h"

#ifndef HYDROID_VERSION
#define HYDROID_VERSION "unknown"
#endif

namespace hydroid {
namespace {

// MATLAB's iskeyword() list plus Octave's reserved words (an export must load in both).
const std::set<std::string> kMatlabKeywords = {
    "break", "case", "catch", "classdef", "continue", "else", "elseif", "end", "for", "function", "global", "if",
    "otherwise", "parfor", "persistent", "return", "spmd", "switch", "try", "while",
    // Octave
    "do", "until", "unwind_protect", "unwind_protect_cleanup", "end_unwind_protect", "end_try_catch", "endfor",
    "endif", "endwhile", "endfunction", "endswitch", "endparfor", "endclassdef", "endevents", "endenumeration",
    "endmethods", "endproperties", "endspmd", "enumeration", "events", "methods", "properties", "__FILE__",
    "__LINE__"};

// MATLAB's namelengthmax.
constexpr std::size_t kMatlabMaxIdentifier = 63;

// Modelica Language Specification 3.5, §2.3.3 keywords.
const std::set<std::string> kModelicaKeywords = {
    "algorithm", "and", "annotation", "block", "break", "class", "connect", "connector", "constant",
    "constrainedby", "der", "discrete", "each", "else", "elseif", "elsewhen", "encapsulated", "end",
    "enumeration", "equation", "expandable", "extends", "external", "false", "final", "flow", "for",
    "function", "if", "import", "impure", "in", "initial", "inner", "input", "loop", "model", "not",
    "operator", "or", "outer", "output", "package", "parameter", "partial", "protected", "public", "pure",
    "record", "redeclare", "replaceable", "return", "stream", "then", "true", "type", "when", "while", "within"};

bool is_ascii_alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 && static_cast<unsigned char>(c) < 128; }
bool is_ascii_alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 && static_cast<unsigned char>(c) < 128; }

// Letters, digits and '_' kept, anything else '_' (one '_' per UTF-8 character, not per byte).
std::string word_characters(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c & 0xC0) == 0x80) continue;  // continuation byte of a character already replaced
    out += is_ascii_alnum(static_cast<char>(c)) || c == '_' ? static_cast<char>(c) : '_';
  }
  return out;
}

std::string one_line(const std::string& text) {
  std::string out = text;
  std::replace(out.begin(), out.end(), '\n', ' ');
  std::replace(out.begin(), out.end(), '\r', ' ');
  return out;
}

/// A MATLAB character-array literal's content: one line, quotes doubled.
std::string matlab_text(const std::string& text) {
  std::string out;
  for (const char c : one_line(text)) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out;
}

std::string g17(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string short_number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// Shortest decimal that reads back as x (nlohmann's serialiser: Grisu2 with round-trip guarantee).
std::string round_trip_number(double x) { return nlohmann::json(x).dump(); }

// Hands out identifiers, appending _2, _3, ... to a name already taken (shortening the name
// first where the language limits identifier length).
class UniqueNames {
 public:
  explicit UniqueNames(std::size_t max_length = std::string::npos) : max_length_(max_length) {}

  std::string take(const std::string& wanted) {
    std::string name = wanted;
    for (int k = 2; !taken_.insert(name).second; ++k) {
      const std::string suffix = "_" + std::to_string(k);
      const std::size_t keep =
          max_length_ == std::string::npos ? wanted.size() : std::min(wanted.size(), max_length_ - suffix.size());
      name = wanted.substr(0, keep) + suffix;
    }
    return name;
  }

 private:
  std::size_t max_length_;
  std::set<std::string> taken_;
};

struct Split {
  std::string component;  ///< empty: the model's own parameter
  std::string field;
};

Split split_name(const std::string& name) {
  const std::size_t dot = name.find('.');
  if (dot == std::string::npos) return {"", name};
  return {name.substr(0, dot), name.substr(dot + 1)};
}

std::string status_text(const Parameter& p) {
  return p.free ? "fitted" : "fixed";
}

void provenance_lines(const ParameterSet& set, const std::string& prefix, std::string& out) {
  out += prefix + "exported by hydroid " + std::string(HYDROID_VERSION) +
         (set.source_path.empty() ? std::string() : " from " + one_line(set.source_path)) + "\n";
  if (!set.created.empty() || !set.hydroid_version.empty()) {
    out += prefix + "parameter file written" +
           (set.hydroid_version.empty() ? std::string() : " by hydroid " + one_line(set.hydroid_version)) +
           (set.created.empty() ? std::string() : " at " + one_line(set.created)) + "\n";
  }
  for (const auto& d : set.datasets) out += prefix + "dataset: " + one_line(d.path) + " (sha256 " + d.sha256 + ")\n";
}

std::string modelica_string(const std::string& text) {
  std::string out;
  for (const char c : one_line(text)) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

ExportFormat parse_export_format(const std::string& name) {
  if (name == "json") return ExportFormat::kJson;
  if (name == "matlab") return ExportFormat::kMatlab;
  if (name == "modelica") return ExportFormat::kModelica;
  throw InputError("unknown export format '" + name + "' (choose json, matlab or modelica)");
}

std::string export_parameter_set(const ParameterSet& set, ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson:
      return export_json(set);
    case ExportFormat::kMatlab:
      return export_matlab(set);
    case ExportFormat::kModelica:
      return export_modelica(set);
  }
  return export_json(set);
}

std::string export_json(const ParameterSet& set) { return parameter_set_text(set); }

std::string matlab_identifier(const std::string& text) {
  std::string id = word_characters(text);
  if (id.empty() || !is_ascii_alpha(id.front())) id = "x" + id;
  if (id.size() > kMatlabMaxIdentifier) id.resize(kMatlabMaxIdentifier);
  if (kMatlabKeywords.count(id) != 0) id += "_";
  return id;
}

std::string modelica_identifier(const std::string& text) {
  std::string id = word_characters(text);
  if (id.empty() || !is_ascii_alpha(id.front())) id = "p" + id;
  if (kModelicaKeywords.count(id) != 0) id += "_";
  return id;
}

std::string modelica_record_name(const std::string& model) {
  std::string out;
  bool capital = true;
  for (const char c : word_characters(model)) {
    if (c == '_') {
      capital = true;
      continue;
    }
    out += capital ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    capital = false;
  }
  if (out.empty() || !is_ascii_alpha(out.front())) out = "P" + out;
  return out + "Parameters";
}

std::string export_matlab(const ParameterSet& set) {
  std::string out;
  out += "% Parameters of model '" + one_line(set.model) + "' identified by hydroid (SI units).\n";
  out += "% Octave/MATLAB script: run it to create the structs below.\n";
  provenance_lines(set, "% ", out);
  out += "% fitted: estimated by the fit that wrote the file, \xC2\xB1 its standard error; fixed: held constant.\n";

  // Top-level struct names: `effects`, then components in order of first appearance.
  UniqueNames structs(kMatlabMaxIdentifier);
  const std::string effects_struct = set.effects.empty() ? std::string() : structs.take("effects");
  const std::string structure_struct = set.structure.empty() ? std::string() : structs.take("structure");
  std::vector<std::string> components;  // raw component names ("" = the model itself), in order
  for (const auto& p : set.parameters) {
    const std::string c = split_name(p.name).component;
    if (std::find(components.begin(), components.end(), c) == components.end()) components.push_back(c);
  }
  std::map<std::string, std::string> struct_of;
  for (const auto& c : components) struct_of[c] = structs.take(matlab_identifier(c.empty() ? set.model : c));

  if (!set.effects.empty()) {
    out += "\n% effects (switches of the model)\n";
    UniqueNames fields(kMatlabMaxIdentifier);
    for (const auto& [name, on] : set.effects) {
      const std::string field = fields.take(matlab_identifier(name));
      out += effects_struct + "." + field + " = " + (on ? "true" : "false") + ";";
      if (field != name) out += "  % effect '" + one_line(name) + "'";
      out += "\n";
    }
  }
  if (!set.structure.empty()) {
    out += "\n% structure (choices of the model's form)\n";
    UniqueNames fields(kMatlabMaxIdentifier);
    for (const auto& [name, choice] : set.structure) {
      const std::string field = fields.take(matlab_identifier(name));
      out += structure_struct + "." + field + " = '" + matlab_text(choice) + "';";
      if (field != name) out += "  % structure option '" + one_line(name) + "'";
      out += "\n";
    }
  }

  for (const auto& c : components) {
    out += "\n% " + (c.empty() ? one_line(set.model) + " (the model's own parameters)" : one_line(c)) + "\n";
    UniqueNames fields(kMatlabMaxIdentifier);
    for (const auto& p : set.parameters) {
      const Split s = split_name(p.name);
      if (s.component != c) continue;
      const std::string field = fields.take(matlab_identifier(s.field));
      const std::string target = struct_of[c] + "." + field;
      out += target + " = " + g17(p.value) + ";  % " + (p.unit.empty() ? "-" : one_line(p.unit));
      if (p.standard_error) out += ", \xC2\xB1 " + short_number(*p.standard_error);
      out += " (" + status_text(p) + ")";
      const std::string natural = (c.empty() ? matlab_identifier(set.model) : c) + "." + s.field;
      if (target != natural) out += " [parameter '" + one_line(p.name) + "']";
      out += "\n";
    }
  }
  return out;
}

std::string export_modelica(const ParameterSet& set) {
  const std::string record = modelica_record_name(set.model);
  std::string out;
  out += "record " + record + " \"Parameters of model " + modelica_string(set.model) +
         " identified by hydroid (SI units)\"\n";
  out += "  extends Modelica.Icons.Record;\n";
  provenance_lines(set, "  // ", out);

  UniqueNames names;
  names.take(record);  // a component may not share the record's name
  if (!set.effects.empty()) {
    out += "  // effects (switches of the model)\n";
    for (const auto& [name, on] : set.effects) {
      out += "  parameter Boolean " + names.take(modelica_identifier(name)) + " = " + (on ? "true" : "false") +
             " \"effect " + modelica_string(name) + "\";\n";
    }
  }
  if (!set.structure.empty()) {
    out += "  // structure (choices of the model's form)\n";
    for (const auto& [name, choice] : set.structure) {
      out += "  parameter String " + names.take(modelica_identifier(name)) + " = \"" + modelica_string(choice) +
             "\" \"structure option " + modelica_string(name) + "\";\n";
    }
  }
  std::string current_component = "\x01";  // no component yet
  for (const auto& p : set.parameters) {
    const Split s = split_name(p.name);
    if (s.component != current_component) {
      out += "  // " + (s.component.empty() ? "model " + one_line(set.model) : one_line(s.component)) + "\n";
      current_component = s.component;
    }
    const std::string id =
        names.take(modelica_identifier(s.component.empty() ? s.field : s.component + "_" + s.field));
    const auto unit = modelica_unit(p.unit);
    std::string description = p.name + ": " + (p.description.empty() ? std::string() : p.description + "; ") +
                              status_text(p);
    if (p.standard_error) description += ", standard error " + short_number(*p.standard_error) + " " + p.unit;
    if (!unit) description += " [unit " + p.unit + "]";  // not expressible in Modelica's unit syntax
    out += "  parameter Real " + id + (unit ? "(unit=\"" + *unit + "\")" : std::string()) + " = " +
           round_trip_number(p.value) + " \"" + modelica_string(description) + "\";\n";
  }
  out += "end " + record + ";\n";
  return out;
}

}  // namespace hydroid
