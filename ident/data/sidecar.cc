#include "ident/data/sidecar.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "ident/data/raw_table.h"
#include "ident/io/input_file.h"
#include "models/system/input_hold.h"

namespace hydroid {
namespace {

std::string type_name(const nlohmann::json& value) { return value.type_name(); }

}  // namespace

SourceLocation Sidecar::locate(const std::string& section, const std::string& key) const {
  const std::string section_pointer = json_pointer("", section);
  if (!document.contains(section_pointer)) return {path, 0, 0};
  const std::string key_pointer = json_pointer(section_pointer, key);
  return document.key_at(!key.empty() && document.contains(key_pointer) ? key_pointer : section_pointer);
}

std::string sidecar_path_for(const std::string& data_path) {
  return std::filesystem::path(data_path).replace_extension(".json").string();
}

Sidecar read_sidecar(const std::string& path) {
  Sidecar sidecar;
  sidecar.path = path;
  const ParsedJson<nlohmann::json> parsed =
      parse_json(read_input_file(path, "sidecar", InputFileKind::json), path, {"sidecar", {}});
  const nlohmann::json& root = parsed.value;
  sidecar.document = parsed.document;
  if (!root.is_object()) {
    throw InputError({path, 1, 1}, "sidecar: expected a JSON object {...} at the top level, found " +
                                       type_name(root));
  }

  auto location_of = [&](const std::string& key) { return sidecar.document.key_at(json_pointer("", key)); };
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
  sidecar.processing = parse_signal_processing(root, "", sidecar.document, "sidecar");
  return sidecar;
}

}  // namespace hydroid
