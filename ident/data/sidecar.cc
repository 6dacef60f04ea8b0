#include "ident/data/sidecar.h"

#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "ident/data/raw_table.h"
#include "ident/fit/json_locator.h"
#include "models/system/input_hold.h"

namespace hydroid {
namespace {

SourceLocation location_of_offset(const std::string& path, const std::string& text, std::size_t offset) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {path, line, column};
}

/// Offset of the JSON key `"key"` (followed by ':') at or after `from`, or npos.
std::size_t find_key(const std::string& text, const std::string& key, std::size_t from) {
  const std::string quoted = "\"" + key + "\"";
  for (std::size_t at = text.find(quoted, from); at != std::string::npos; at = text.find(quoted, at + 1)) {
    std::size_t after = at + quoted.size();
    while (after < text.size() && std::isspace(static_cast<unsigned char>(text[after]))) ++after;
    if (after < text.size() && text[after] == ':') return at;
  }
  return std::string::npos;
}

std::string type_name(const nlohmann::json& value) { return value.type_name(); }

}  // namespace

SourceLocation Sidecar::locate(const std::string& section, const std::string& key) const {
  const std::size_t section_at = find_key(text, section, 0);
  if (section_at == std::string::npos) return {path, 0, 0};
  const std::size_t key_at = key.empty() ? std::string::npos : find_key(text, key, section_at + 1);
  return location_of_offset(path, text, key_at == std::string::npos ? section_at : key_at);
}

std::string sidecar_path_for(const std::string& data_path) {
  return std::filesystem::path(data_path).replace_extension(".json").string();
}

Sidecar read_sidecar(const std::string& path) {
  Sidecar sidecar;
  sidecar.path = path;
  sidecar.text = data_detail::read_whole_file(path, "sidecar");

  nlohmann::json root;
  try {
    root = nlohmann::json::parse(sidecar.text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message carries "at line L, column C"; reuse its position for the location prefix.
    SourceLocation where{path, 0, 0};
    std::smatch match;
    const std::string message = e.what();
    if (std::regex_search(message, match, std::regex("line ([0-9]+), column ([0-9]+)"))) {
      where.line = std::stoi(match[1]);
      where.column = std::stoi(match[2]);
    } else if (e.byte > 0) {
      where = location_of_offset(path, sidecar.text, e.byte - 1);
    }
    throw InputError(where, "sidecar is not valid JSON: " + message);
  }
  if (!root.is_object()) {
    throw InputError({path, 1, 1}, "sidecar: expected a JSON object {...} at the top level, found " +
                                       type_name(root));
  }

  auto location_of = [&](const std::string& key) {
    const std::size_t at = find_key(sidecar.text, key, 0);
    return at == std::string::npos ? SourceLocation{path, 0, 0}
                                   : location_of_offset(path, sidecar.text, at);
  };
  auto read_string = [&](const std::string& key, const nlohmann::json& value) {
    if (!value.is_string()) {
      throw InputError(location_of(key), "sidecar: \"" + key + "\" must be a string, found " + type_name(value));
    }
    return value.get<std::string>();
  };
  auto read_string_map = [&](const std::string& key, const nlohmann::json& value,
                             std::map<std::string, std::string>& into) {
    if (!value.is_object()) {
      throw InputError(location_of(key), "sidecar: \"" + key +
                                             "\" must be an object {\"file column\": \"...\"}, found " +
                                             type_name(value));
    }
    for (const auto& [column, entry] : value.items()) {
      if (!entry.is_string() || entry.get<std::string>().empty()) {
        throw InputError(sidecar.locate(key, column), "sidecar: \"" + key + "\" entry \"" + column +
                                                          "\" must be a non-empty string, found " +
                                                          (entry.is_string() ? std::string("\"\"") : type_name(entry)));
      }
      into[column] = entry.get<std::string>();
    }
  };

  for (const auto& [key, value] : root.items()) {
    if (key == "description") {
      sidecar.description = read_string(key, value);
    } else if (key == "rig") {
      sidecar.rig = read_string(key, value);
    } else if (key == "reference") {
      sidecar.reference = read_string(key, value);
    } else if (key == "notes") {
      sidecar.notes = read_string(key, value);
    } else if (key == "units") {
      read_string_map(key, value, sidecar.units);
    } else if (key == "columns") {
      read_string_map(key, value, sidecar.columns);
    } else if (key == "noise") {
      if (!value.is_object()) {
        throw InputError(location_of(key), "sidecar: \"noise\" must be an object {\"file column\": std}, found " +
                                               type_name(value));
      }
      for (const auto& [column, entry] : value.items()) {
        if (!entry.is_number() || entry.get<double>() < 0.0) {
          throw InputError(sidecar.locate(key, column),
                           "sidecar: \"noise\" entry \"" + column +
                               "\" must be a number >= 0 (std in the column's file unit), found " + entry.dump());
        }
        sidecar.noise[column] = entry.get<double>();
      }
    } else if (key == "hold") {
      read_string_map(key, value, sidecar.hold);
      for (const auto& [column, hold] : sidecar.hold) {
        if (!input_hold_from_name(hold)) {
          throw InputError(sidecar.locate(key, column), "sidecar: \"hold\" entry \"" + column + "\" must be \"zero_order\" "
                                                        "(held until the next sample) or \"linear\", found \"" + hold + "\"");
        }
      }
    } else if (is_signal_processing_key(key)) {
      continue;  // read below, with JSON-pointer locations
    } else {
      throw InputError(location_of(key), "sidecar: unknown key \"" + key +
                                             "\"; expected description, rig, reference, notes, units, columns, noise, "
                                             "hold, resample, derive, decimate");
    }
  }
  sidecar.processing = parse_signal_processing(root, "", fit::JsonLocator(sidecar.text, path), "sidecar");
  return sidecar;
}

}  // namespace hydroid
