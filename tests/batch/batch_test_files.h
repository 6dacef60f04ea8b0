#pragma once
// Files the batch tests share: small actuator records made by `hydroid generate`, a whole-system
// fit template with friction and leakage free, a record made bad on purpose.

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/command_line.h"

namespace hydroid::batch_test {

namespace fs = std::filesystem;

inline std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// An actuator record with leakage `leakage` and viscous friction `viscous`, noise seed `seed`.
inline std::string generate_spec(const std::string& name, double leakage, double viscous, int seed) {
  nlohmann::json spec = {
      {"name", name},
      {"system", "actuator"},
      {"parameters",
       {{"friction.coulomb_force", 700.0}, {"friction.viscous_coefficient", viscous},
        {"cylinder.leakage_coefficient", leakage}}},
      {"effects", {{"internal_leakage", true}, {"coulomb_friction", true}, {"viscous_friction", true}}},
      {"duration", 1.2},
      {"sample_rate", 500},
      {"seed", seed},
      {"inputs", {{"u", {{"type", "sine"}, {"amplitude", 0.1}, {"frequency", 1.7}}}}},
      {"sensors", {{"y", {{"noise", 5e-6}}}, {"pA", {{"noise", 3000.0}}}, {"pB", {{"noise", 3000.0}}}}},
      {"outputs", {"y", "pA", "pB"}}};
  return spec.dump(2);
}

inline const char* kTemplate = R"({
  "model": "system",
  "options": {"system": "actuator", "effects": ["internal_leakage", "coulomb_friction", "viscous_friction"]},
  "experiments": ["data/rig1_day1.csv"],
  "free": {
    "friction.coulomb_force": {"start": 500, "lower": 0, "upper": 5000},
    "friction.viscous_coefficient": {"start": 2000, "lower": 0, "upper": 20000},
    "cylinder.leakage_coefficient": {"start": 1e-11}
  },
  "signals": {"y": {}, "pA": {}, "pB": {}},
  "solver": {"max_iterations": 60}
}
)";

/// A parameter file's JSON without what measures the run rather than the result: "created" (the
/// clock) and, for whole-system fits, fit_quality.system_fit's wall_seconds and jacobian_cost_ratio
/// (a timing ratio). Everything else must be the same wherever and however often an item runs.
inline nlohmann::ordered_json without_timings(const fs::path& parameter_file) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(read(parameter_file));
  j.erase("created");
  if (j.contains("fit_quality") && j["fit_quality"].contains("system_fit")) {
    j["fit_quality"]["system_fit"].erase("wall_seconds");
    j["fit_quality"]["system_fit"].erase("jacobian_cost_ratio");
  }
  return j;
}

/// `good` with its fifth line (two comments, the header, one row before it) replaced by a row
/// holding a word where the command u belongs: the CSV reader's error names line 5, column 2.
inline void write_bad_record(const fs::path& good, const fs::path& bad) {
  std::istringstream in(read(good));
  std::string text, line;
  int n = 0;
  while (std::getline(in, line)) {
    if (++n == 5) line = "0.004,oops,1,2,3";
    text += line + "\n";
  }
  write(bad, text);
}

/// The MPI tests' campaign in `dir`: records data/r_d1..r_dN.csv by `hydroid generate` from
/// generate_spec (day d: leakage (2 + 0.2 d)e-11, viscous friction 3000 + 50 d, seed 60 + d) with
/// `spec_changes` merged in, data/r_d9.csv made bad from r_d1, and template.fit.json (kTemplate on
/// r_d1). Returns "" or the output of the generate that failed.
inline std::string write_campaign(const fs::path& dir, int days, const nlohmann::json& spec_changes = nlohmann::json::object()) {
  fs::create_directories(dir / "data");
  for (int day = 1; day <= days; ++day) {
    const std::string name = "r_d" + std::to_string(day);
    nlohmann::json spec = nlohmann::json::parse(generate_spec(name, (2.0 + 0.2 * day) * 1e-11, 3000.0 + 50 * day, 60 + day));
    spec.merge_patch(spec_changes);
    write(dir / (name + ".spec.json"), spec.dump(2));
    const auto run = test_support::run_hydroid("generate " + (dir / (name + ".spec.json")).string() + " -o " +
                                               (dir / "data").string());
    if (run.code != 0) return run.output;
  }
  write_bad_record(dir / "data" / "r_d1.csv", dir / "data" / "r_d9.csv");
  nlohmann::ordered_json config = nlohmann::ordered_json::parse(kTemplate);
  config["experiments"][0] = "data/r_d1.csv";
  write(dir / "template.fit.json", config.dump(2));
  return "";
}

/// A manifest OUTPUT.json in `dir` fitting the template to every data/{rig}_d{date}.csv into OUTPUT/,
/// summarising the leakage; returns its path.
inline std::string write_campaign_manifest(const fs::path& dir, const std::string& output) {
  nlohmann::ordered_json m = {{"configuration", "template.fit.json"},
                              {"output", output},
                              {"globs", {{{"experiments", "data/{rig}_d{date}.csv"}}}},
                              {"summary", {{"parameters", {"cylinder.leakage_coefficient"}}}}};
  write(dir / (output + ".json"), m.dump(2));
  return (dir / (output + ".json")).string();
}

}  // namespace hydroid::batch_test
