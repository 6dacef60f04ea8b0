// Bundled datasets (datasets/): every CSV has a README entry, loads through the data contract with
// the signals that entry lists, has its truth in datasets/truth/ (not beside the CSV); two small
// ones regenerate byte-for-byte from their specs (same generator as scripts/make-datasets).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "ident/data/experiment.h"

namespace fs = std::filesystem;

namespace {

const fs::path kDatasets = fs::path(HYDROID_SOURCE_DIR) / "datasets";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// README entries: "### NAME" headings, each with a "- **Signals:** a, b, c" line.
std::map<std::string, std::vector<std::string>> readme_entries() {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream in(read_text(kDatasets / "README.md"));
  std::string line, current;
  const std::regex heading(R"(^### ([A-Za-z0-9_]+)\s*$)");
  const std::regex signals(R"(^- \*\*Signals:\*\* (.*)$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, heading)) {
      current = m[1];
      out[current];
    } else if (!current.empty() && std::regex_match(line, m, signals)) {
      std::istringstream list(m[1].str());
      std::string name;
      while (std::getline(list, name, ',')) {
        name.erase(0, name.find_first_not_of(" `"));
        name.erase(name.find_last_not_of(" `.") + 1);
        if (!name.empty()) out[current].push_back(name);
      }
    }
  }
  return out;
}

std::vector<std::string> bundled_csvs() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kDatasets))
    if (e.path().extension() == ".csv") names.push_back(e.path().stem().string());
  return names;
}

TEST(Datasets, EveryCsvHasReadmeEntryAndLoadsWithItsSignals) {
  const auto entries = readme_entries();
  const std::vector<std::string> names = bundled_csvs();
  EXPECT_GE(names.size(), 13u);  // valve data 1-5, boom data 4 and 8, six table-actuator tests
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const auto it = entries.find(name);
    ASSERT_NE(it, entries.end()) << "no README entry for " << name;
    ASSERT_FALSE(it->second.empty()) << "README entry lists no signals";
    const hydroid::Experiment e = hydroid::load_experiment((kDatasets / (name + ".csv")).string());
    EXPECT_GT(e.size(), 1000u);
    EXPECT_TRUE(e.uniform_sampling);
    EXPECT_EQ(e.rig.rfind("simulated: ", 0), 0u) << e.rig;
    EXPECT_FALSE(e.description.empty());
    for (const std::string& s : it->second) {
      if (s == "t") continue;
      const hydroid::Signal* sig = e.find(s);
      ASSERT_NE(sig, nullptr) << "signal " << s;
      EXPECT_EQ(sig->values.size(), e.size());
      // Every measured channel states its sensor noise; the command u is the controller's exact output.
      if (s != "u") {
        EXPECT_GT(sig->noise_std, 0.0) << s << ": sensor noise stated in the sidecar";
      }
    }
  }
}

TEST(Datasets, TruthIsKeptApartFromWhatFitsRead) {
  for (const std::string& name : bundled_csvs()) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(fs::exists(kDatasets / (name + ".truth.json")));
    EXPECT_TRUE(fs::exists(kDatasets / "truth" / (name + ".truth.json")));
    EXPECT_TRUE(fs::exists(kDatasets / "specs" / (name + ".json")));
  }
  for (const char* n : {"boom", "actuator", "valve_bench"})
    EXPECT_TRUE(fs::exists(kDatasets / "nominal" / (std::string(n) + ".json"))) << n;
}

#ifdef DATASETS_GENERATE_TOOL
// Regenerates from the spec exactly as scripts/make-datasets does (cwd datasets/, relative spec
// path), then compares bytes: CSV, truth file, and sidecar after the script's rig rename.
void expect_regenerates(const std::string& name, const std::string& system) {
  const fs::path tmp = fs::temp_directory_path() / ("hydroid_datasets_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string cmd = "cd '" + kDatasets.string() + "' && '" + std::string(DATASETS_GENERATE_TOOL) + "' specs/" +
                          name + ".json -o '" + tmp.string() + "' --force > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(read_text(tmp / (name + ".csv")), read_text(kDatasets / (name + ".csv")));
  EXPECT_EQ(read_text(tmp / (name + ".truth.json")), read_text(kDatasets / "truth" / (name + ".truth.json")));
  std::string sidecar = read_text(tmp / (name + ".json"));
  const std::string from = "\"rig\": \"simulated\"";
  const auto at = sidecar.find(from);
  ASSERT_NE(at, std::string::npos);
  sidecar.replace(at, from.size(), "\"rig\": \"simulated: " + system + "\"");
  EXPECT_EQ(sidecar, read_text(kDatasets / (name + ".json")));
  fs::remove_all(tmp);
}

TEST(Datasets, ValveStepDataRegeneratesByteForByte) { expect_regenerates("valve_data3", "valve_bench"); }
TEST(Datasets, ValveFlowDataRegeneratesByteForByte) { expect_regenerates("valve_data1", "valve_bench"); }
#endif

#ifdef DRIVE_FRICTION_TOOL
// The friction-benchmark drive: its own reference simulator (tests/datasets/drive_friction_tool.cc).
TEST(Datasets, DriveFrictionRegeneratesByteForByte) {
  const fs::path tmp = fs::temp_directory_path() / ("hydroid_datasets_drive_" + std::to_string(::getpid()));
  const std::string cmd = "'" + std::string(DRIVE_FRICTION_TOOL) + "' -o '" + tmp.string() + "' --force > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* name : {"drive_friction.csv", "drive_friction.json", "drive_friction_validation.csv",
                           "drive_friction_validation.json"}) {
    EXPECT_EQ(read_text(tmp / name), read_text(kDatasets / "examples" / name)) << name;
    EXPECT_LT(fs::file_size(kDatasets / "examples" / name), 1500000u) << name;
  }
  EXPECT_EQ(read_text(tmp / "drive_friction.truth.json"), read_text(kDatasets / "truth" / "drive_friction.truth.json"));
  fs::remove_all(tmp);
}
#endif

}  // namespace
