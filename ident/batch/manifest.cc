#include "ident/batch/manifest.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "ident/batch/recording_pattern.h"
#include "ident/io/input_file.h"

namespace hydroid::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string resolve(const std::string& folder, const std::string& path) {
  if (fs::path(path).is_absolute()) return path;
  return (fs::path(folder) / path).lexically_normal().string();
}

class ManifestReader {
 public:
  ManifestReader(const JsonDocument& loc, std::string folder) : loc_(loc), folder_(std::move(folder)) {}

  std::string string(const json& j, const std::string& pointer) const {
    if (!j.is_string() || j.get<std::string>().empty())
      throw loc_.error(pointer, "expected a non-empty string, found " + j.dump());
    return j.get<std::string>();
  }

  std::vector<std::string> strings(const json& j, const std::string& pointer) const {
    if (!j.is_array()) throw loc_.error(pointer, "expected an array of strings, found " + std::string(j.type_name()));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(string(j[i], json_pointer(pointer, i)));
    return out;
  }

  int integer(const json& j, const std::string& pointer, int min) const {
    if (!j.is_number_integer() || j.get<long>() < min || j.get<long>() > 1 << 20)
      throw loc_.error(pointer, "expected an integer >= " + std::to_string(min) + ", found " + j.dump());
    return j.get<int>();
  }

  /// Recordings of an explicit item: paths resolved against the manifest's folder.
  std::vector<std::string> recordings(const json& j, const std::string& pointer) const {
    std::vector<std::string> out = strings(j, pointer);
    if (out.empty()) throw loc_.error(pointer, "expected at least one recording");
    for (auto& p : out) p = resolve(folder_, p);
    return out;
  }

  void keys_of(const json& entry, const std::string& pointer, BatchItem* item) const {
    if (entry.contains("rig")) item->rig = string(entry["rig"], pointer + "/rig");
    if (entry.contains("date")) item->date = string(entry["date"], pointer + "/date");
    if (entry.contains("test")) item->test = string(entry["test"], pointer + "/test");
  }

  BatchItem item(const json& entry, const std::string& pointer) const {
    loc_.require_known_keys(entry, pointer, {"name", "rig", "date", "test", "experiments", "validation"});
    BatchItem item;
    item.pointer = pointer;
    keys_of(entry, pointer, &item);
    if (!entry.contains("experiments")) throw loc_.error(pointer, "missing \"experiments\": the item's recordings");
    item.experiments = recordings(entry["experiments"], pointer + "/experiments");
    if (entry.contains("validation")) item.validation = recordings(entry["validation"], pointer + "/validation");
    if (entry.contains("name")) item.name = string(entry["name"], pointer + "/name");
    return item;
  }

  std::vector<BatchItem> glob(const json& entry, const std::string& pointer) const {
    loc_.require_known_keys(entry, pointer, {"experiments", "validation", "rig", "date", "test"});
    if (!entry.contains("experiments"))
      throw loc_.error(pointer, "missing \"experiments\": the pattern of the recordings, e.g. \"data/{rig}/{date}.csv\"");
    const std::string pattern = string(entry["experiments"], pointer + "/experiments");
    std::string problem;
    const std::vector<PatternMatch> matches = expand_pattern(pattern, folder_, &problem);
    if (!problem.empty()) throw loc_.error(pointer + "/experiments", problem);
    if (matches.empty())
      throw loc_.error(pointer + "/experiments", "pattern \"" + pattern + "\" matches no file below " +
                                                     (folder_.empty() ? std::string(".") : folder_));
    std::string validation;
    if (entry.contains("validation")) validation = string(entry["validation"], pointer + "/validation");
    std::vector<BatchItem> items;
    for (const PatternMatch& match : matches) {
      BatchItem item;
      item.pointer = pointer;
      keys_of(entry, pointer, &item);
      for (const auto& [key, value] : match.keys) {
        if (key == "rig") item.rig = value;
        if (key == "date") item.date = value;
        if (key == "test") item.test = value;
      }
      item.experiments = {match.path};
      if (!validation.empty()) {
        const std::string filled = fill_pattern(validation, match.keys, &problem);
        if (!problem.empty()) throw loc_.error(pointer + "/validation", problem);
        item.validation = {resolve(folder_, filled)};
      }
      items.push_back(std::move(item));
    }
    return items;
  }

 private:
  const JsonDocument& loc_;
  std::string folder_;
};

bool valid_name(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name == "summary") return false;
  for (const unsigned char c : name)
    if (!std::isalnum(c) && c != '.' && c != '_' && c != '-') return false;
  return true;
}

/// rig_date_test (the keys given), else the first recording's stem; characters a file name should
/// not hold become '-'.
std::string derived_name(const BatchItem& item) {
  std::string name;
  for (const std::string* key : {&item.rig, &item.date, &item.test})
    if (!key->empty()) name += (name.empty() ? "" : "_") + *key;
  if (name.empty()) name = fs::path(item.experiments.front()).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '-';
  return name;
}

/// "file:line:column" of a manifest entry, without format_location's trailing ": ".
std::string where(const JsonDocument& loc, const std::string& pointer) {
  std::string text = format_location(loc.at(pointer));
  if (text.size() >= 2) text.resize(text.size() - 2);
  return text;
}

}  // namespace

BatchManifest parse_batch_manifest(const std::string& text, const std::string& path) {
  JsonFileKind kind{"batch manifest", {}};
  const ParsedJson<json> parsed = parse_json(text, path, kind);
  const json& j = parsed.value;
  BatchManifest m;
  m.path = path;
  m.json = j;
  m.locator = parsed.document;
  const JsonDocument& loc = m.locator;
  const std::string folder = fs::path(path).parent_path().string();
  const ManifestReader r(loc, folder);
  loc.require_known_keys(j, "", {"description", "kind", "configuration", "output", "items", "globs", "summary", "diagnose"});

  const std::string kind_name = j.contains("kind") ? r.string(j["kind"], "/kind") : "fit";
  if (kind_name == "fit") {
    m.kind = BatchKind::kFit;
  } else if (kind_name == "diagnose") {
    m.kind = BatchKind::kDiagnose;
  } else {
    throw loc.error("/kind", "expected \"fit\" (any hydroid fit configuration) or \"diagnose\", found \"" + kind_name + "\"");
  }
  if (!j.contains("configuration")) throw loc.error("", "missing \"configuration\": the fit configuration each item runs");
  m.configuration = resolve(folder, r.string(j["configuration"], "/configuration"));
  if (!j.contains("output")) throw loc.error("", "missing \"output\": the folder for the items' results and the summary");
  m.output = resolve(folder, r.string(j["output"], "/output"));

  if (j.contains("items")) {
    if (!j["items"].is_array()) throw loc.error("/items", "expected an array of items");
    for (std::size_t i = 0; i < j["items"].size(); ++i)
      m.items.push_back(r.item(j["items"][i], json_pointer("/items", i)));
  }
  if (j.contains("globs")) {
    if (!j["globs"].is_array()) throw loc.error("/globs", "expected an array of recording patterns");
    for (std::size_t i = 0; i < j["globs"].size(); ++i)
      for (BatchItem& item : r.glob(j["globs"][i], json_pointer("/globs", i))) m.items.push_back(std::move(item));
  }
  if (m.items.empty()) throw loc.error("", "no items: give \"items\" or \"globs\"");

  std::map<std::string, std::string> first_pointer;  // name -> pointer of the entry that made it first
  for (BatchItem& item : m.items) {
    const bool named = !item.name.empty();
    if (!named) item.name = derived_name(item);
    const std::string at = named ? item.pointer + "/name" : item.pointer;
    if (!valid_name(item.name))
      throw loc.error(at, "item name \"" + item.name + "\" is not a file stem: use letters, digits, '.', '_' and '-' "
                          "(and not \"summary\")");
    const auto [it, fresh] = first_pointer.emplace(item.name, item.pointer);
    if (!fresh)
      throw loc.error(at, "item name \"" + item.name + "\" repeats the item of " + it->second + " (" +
                              where(loc, it->second) + "); give \"name\" or a distinguishing key");
  }

  if (j.contains("summary")) {
    const json& s = j["summary"];
    loc.require_known_keys(s, "/summary", {"parameters", "drift_sigma"});
    if (s.contains("parameters")) m.summary_parameters = r.strings(s["parameters"], "/summary/parameters");
    if (s.contains("drift_sigma")) {
      if (!s["drift_sigma"].is_number() || !(s["drift_sigma"].get<double>() > 0.0))
        throw loc.error("/summary/drift_sigma", "expected a number > 0, found " + s["drift_sigma"].dump());
      m.drift_sigma = s["drift_sigma"].get<double>();
    }
  }
  if (j.contains("diagnose")) {
    if (m.kind != BatchKind::kDiagnose) throw loc.error("/diagnose", "a \"diagnose\" block needs \"kind\": \"diagnose\"");
    const json& d = j["diagnose"];
    loc.require_known_keys(d, "/diagnose", {"threads", "max_effects", "candidates"});
    if (d.contains("threads")) m.diagnose.threads = r.integer(d["threads"], "/diagnose/threads", 1);
    if (d.contains("max_effects")) m.diagnose.max_effects = r.integer(d["max_effects"], "/diagnose/max_effects", 0);
    if (d.contains("candidates")) m.diagnose.candidates = r.strings(d["candidates"], "/diagnose/candidates");
  }
  return m;
}

BatchManifest read_batch_manifest(const std::string& path) {
  return parse_batch_manifest(read_input_file(path, "batch manifest", InputFileKind::json), path);
}

std::string describe_item(const BatchManifest& manifest, const BatchItem& item) {
  return "item \"" + item.name + "\" (" + where(manifest.locator, item.pointer) + ", " + item.pointer + ")";
}

}  // namespace hydroid::batch
