// Parameter files: round trips (values bit-exact, order, effects, provenance, correlation), every
// rejection of a bad file with the file:line:column it names, and the checks against a model's table.

#include "ident/params/parameter_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "ident/core/input_error.h"
#include "ident/core/nearest_name.h"
#include "ident/core/utc_time.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A fresh directory per test (removed at the end), so tests never see each other's files.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("hydroid_params_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The file format with boom-like and invented names (payload_mass): the model is not a registered
// system, because read_parameter_set checks a system's file against its table (check_parameter_set).
ParameterSet example_set() {
  ParameterSet set;
  set.model = "boom_sketch";
  set.hydroid_version = "0.1.0";
  set.created = "2026-12-12T21:00:00Z";
  set.effects = {{"coulomb_friction", true}, {"transport_delay", false}};
  set.structure = {{"opening_interpolation", "linear"}};
  Parameter w;
  w.name = "valve.natural_frequency";
  w.value = 40.5;
  w.unit = "rad/s";
  w.free = true;
  w.standard_error = 0.3;
  w.lower = 5.0;
  w.upper = 300.0;
  w.description = "natural frequency of the spool position response";
  Parameter f;
  f.name = "friction.coulomb_force";
  f.value = 6.0e3 / 7.0;  // not a short decimal: exercises exact round trip
  f.unit = "N";
  f.free = true;
  f.standard_error = 12.25;
  Parameter m;
  m.name = "payload_mass";  // no dot: belongs to the model itself
  m.value = 350.0;
  m.unit = "kg";
  set.parameters = {w, f, m};
  set.datasets = {{"datasets/boom_step.csv", std::string(64, 'a')}, {"datasets/boom_sine.csv", std::string(64, '0')}};
  set.fit_configuration = {{"solver", "levenberg_marquardt"}, {"max_iterations", 200}};
  set.fit_quality = {{"boom_step", {{"position", {{"rms", 1.5e-4}, {"nrmse", 0.012}}}}}};
  set.correlation = {{"names", {"valve.natural_frequency", "friction.coulomb_force"}},
                     {"matrix", {{1.0, -0.25}, {-0.25, 1.0}}}};
  return set;
}

void expect_same_parameter(const Parameter& a, const Parameter& b) {
  EXPECT_EQ(a.name, b.name);
  // Bit-exact, not approximately equal: the file must reproduce the double.
  EXPECT_EQ(std::memcmp(&a.value, &b.value, sizeof(double)), 0) << a.name << ": " << a.value << " vs " << b.value;
  EXPECT_EQ(a.unit, b.unit);
  EXPECT_EQ(a.free, b.free);
  EXPECT_EQ(a.standard_error, b.standard_error);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_EQ(a.description, b.description);
}

void expect_same_set(const ParameterSet& a, const ParameterSet& b) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.hydroid_version, b.hydroid_version);
  EXPECT_EQ(a.created, b.created);
  EXPECT_EQ(a.effects, b.effects);
  EXPECT_EQ(a.structure, b.structure);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (std::size_t i = 0; i < a.parameters.size(); ++i) expect_same_parameter(a.parameters[i], b.parameters[i]);
  ASSERT_EQ(a.datasets.size(), b.datasets.size());
  for (std::size_t i = 0; i < a.datasets.size(); ++i) {
    EXPECT_EQ(a.datasets[i].path, b.datasets[i].path);
    EXPECT_EQ(a.datasets[i].sha256, b.datasets[i].sha256);
  }
  EXPECT_EQ(a.fit_configuration, b.fit_configuration);
  EXPECT_EQ(a.fit_quality, b.fit_quality);
  EXPECT_EQ(a.correlation, b.correlation);
}

// --- round trips -------------------------------------------------------------------------------

TEST(ParameterSetFile, RoundTripKeepsEverythingAndTheOrder) {
  TempDir dir;
  const std::string path = dir.file("boom.json");
  const ParameterSet original = example_set();
  write_parameter_set(original, path, false);
  const ParameterSet back = read_parameter_set(path);
  expect_same_set(original, back);
  EXPECT_EQ(back.source_path, path);
  // Order is the file's, not alphabetical ("friction..." < "payload..." < "valve..." would be sorted).
  EXPECT_EQ(back.parameters[0].name, "valve.natural_frequency");
  EXPECT_EQ(back.parameters[2].name, "payload_mass");
  // Writing what was read gives the same bytes.
  write_parameter_set(back, dir.file("again.json"), false);
  EXPECT_EQ(read_text(path), read_text(dir.file("again.json")));
}

TEST(ParameterSetFile, WrittenLayoutFollowsTheDocumentedKeyOrder) {
  const std::string text = parameter_set_text(example_set());
  const std::vector<std::string> keys = {"\"hydroid_parameter_file\": 1", "\"model\"", "\"hydroid_version\"",
                                         "\"created\"", "\"effects\"", "\"structure\"", "\"parameters\"",
                                         "\"datasets\"",
                                         "\"fit_configuration\"", "\"fit_quality\"", "\"correlation\""};
  std::size_t last = 0;
  for (const auto& k : keys) {
    const std::size_t at = text.find(k);
    ASSERT_NE(at, std::string::npos) << k;
    EXPECT_GT(at, last) << k << " out of order in\n" << text;
    last = at;
  }
  EXPECT_EQ(text.back(), '\n');
}

TEST(ParameterSetFile, DoublesRoundTripBitExactly) {
  // 2000 random doubles over the full exponent range plus hard cases; each must come back with
  // the same bit pattern (nlohmann writes the shortest decimal that round-trips).
  std::mt19937_64 rng(20261212);
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                2.0 / 3.0,
                                -0.0,
                                0.0,
                                5e-324,  // smallest subnormal
                                2.2250738585072014e-308,
                                1.7976931348623157e308,
                                9007199254740993.0,
                                123456789.123456789,
                                1e23,
                                -6.02214076e23};
  std::uniform_int_distribution<std::uint64_t> bits;
  while (values.size() < 2000) {
    const std::uint64_t b = bits(rng);
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) values.push_back(x);
  }
  ParameterSet set;
  set.model = "numbers";
  for (std::size_t i = 0; i < values.size(); ++i) set.set("p" + std::to_string(i), values[i], "-");
  const ParameterSet back = parameter_set_from_text(parameter_set_text(set), "numbers.json");
  ASSERT_EQ(back.parameters.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::memcmp(&values[i], &back.parameters[i].value, sizeof(double)), 0)
        << "value " << i << " = " << values[i];
  }
}

TEST(ParameterSetFile, RefusesToOverwriteWithoutForce) {
  TempDir dir;
  const std::string path = dir.file("boom.json");
  write_text(path, "keep me");
  try {
    write_parameter_set(example_set(), path, false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("--force"));
  }
  EXPECT_EQ(read_text(path), "keep me");
  write_parameter_set(example_set(), path, true);
  EXPECT_EQ(read_parameter_set(path).model, "boom_sketch");
}

TEST(ParameterSetFile, NeverWritesAFileItCouldNotReadBack) {
  TempDir dir;
  const std::string path = dir.file("bad.json");
  ParameterSet set = example_set();
  set.parameters[0].value = 400.0;  // above its upper bound 300
  try {
    write_parameter_set(set, path, false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": not written"));
    EXPECT_THAT(e.what(), HasSubstr("valve.natural_frequency"));
    EXPECT_THAT(e.what(), HasSubstr("outside its bounds [5, 300]"));
  }
  EXPECT_FALSE(fs::exists(path));

  ParameterSet twice = example_set();
  twice.parameters.push_back(twice.parameters[0]);
  try {
    write_parameter_set(twice, path, false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("duplicate parameter 'valve.natural_frequency'"));
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(ParameterSetFile, UnavailableStandardErrorAndInfiniteBoundsAreWrittenAsAbsent) {
  ParameterSet set = example_set();
  set.parameters[0].standard_error = std::nan("");  // covariance not available
  set.parameters[0].lower = -std::numeric_limits<double>::infinity();
  set.parameters[1].upper = std::numeric_limits<double>::infinity();
  TempDir dir;
  write_parameter_set(set, dir.file("p.json"), false);
  const ParameterSet back = read_parameter_set(dir.file("p.json"));
  EXPECT_FALSE(back.parameters[0].standard_error.has_value());
  EXPECT_FALSE(back.parameters[0].lower.has_value());
  EXPECT_EQ(back.parameters[0].upper, 300.0);
  EXPECT_FALSE(back.parameters[1].upper.has_value());

  set.parameters[2].value = std::nan("");  // a value is never optional
  EXPECT_THROW(write_parameter_set(set, dir.file("q.json"), false), InputError);
  EXPECT_FALSE(fs::exists(dir.file("q.json")));
}

TEST(ParameterSetFile, MinimalHandWrittenFileReadsWithDefaults) {
  const ParameterSet set = parameter_set_from_text(
      R"({"hydroid_parameter_file": 1, "model": "friction",
          "parameters": {"coulomb_force": {"value": 6000, "unit": "N"}}})",
      "start.json");
  ASSERT_EQ(set.parameters.size(), 1u);
  EXPECT_EQ(set.value("coulomb_force"), 6000.0);  // an integer literal is a number too
  EXPECT_FALSE(set.parameters[0].free);
  EXPECT_FALSE(set.parameters[0].lower.has_value());
  EXPECT_TRUE(set.effects.empty());
  EXPECT_TRUE(set.correlation.is_null());
  EXPECT_EQ(set.parameters[0].location.line, 2);
  EXPECT_EQ(set.parameters[0].location.column, 26);
}

TEST(ParameterSetFile, NlohmannJsonOverloadReadsSortedOrder) {
  const nlohmann::json j = to_json(example_set());  // converts; nlohmann::json sorts keys
  const ParameterSet set = parameter_set_from_json(j, "memory");
  ASSERT_EQ(set.parameters.size(), 3u);
  EXPECT_EQ(set.parameters[0].name, "friction.coulomb_force");
  EXPECT_EQ(set.value("valve.natural_frequency"), 40.5);
}

// --- accessors ----------------------------------------------------------------------------------

TEST(ParameterSetAccess, FindValueSetEffect) {
  ParameterSet set = example_set();
  set.source_path = "fits/boom.json";
  EXPECT_EQ(set.value("valve.natural_frequency"), 40.5);
  EXPECT_EQ(set.find("nothing"), nullptr);
  set.set("valve.natural_frequency", 41.0, "rad/s");
  EXPECT_EQ(set.value("valve.natural_frequency"), 41.0);
  EXPECT_TRUE(set.find("valve.natural_frequency")->free);  // set() keeps the other fields
  set.set("valve.delay", 0.03, "s");
  EXPECT_EQ(set.parameters.back().name, "valve.delay");
  EXPECT_FALSE(set.parameters.back().free);
  EXPECT_TRUE(set.effect("coulomb_friction"));
  EXPECT_FALSE(set.effect("transport_delay"));
  EXPECT_FALSE(set.effect("not_listed"));
  try {
    set.value("valve.natural_frequncy");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fits/boom.json: parameter 'valve.natural_frequncy' is missing"));
    EXPECT_THAT(e.what(), HasSubstr("nearest name in the file: 'valve.natural_frequency'"));
  }
}

TEST(ParameterSetAccess, Iso8601UtcNowHasTheDocumentedShape) {
  const std::string now = iso8601_utc_now();
  EXPECT_TRUE(std::regex_match(now, std::regex(R"(20[0-9]{2}-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z)")))
      << now;
}

// --- rejected files: each names file:line:column and what was expected ---------------------------

struct BadFile {
  const char* label;
  const char* text;
  const char* location;  ///< "file:line:column" expected at the start of the message
  const char* message;   ///< part of the message
};

// Parameter bodies are laid out on separate lines so that the expected positions are readable:
// line 1 is "{", line 2 the version, line 3 the model, line 4 "parameters", lines 5.. the entries.
const BadFile kBadFiles[] = {
    {"not_json", "{\n  \"model\": \"boom\",\n  \"parameters\": ,\n}", "bad.json:3:17",
     "not valid JSON: syntax error while parsing value - unexpected ','"},
    {"truncated", "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\"\n", "bad.json:4:1",
     "not valid JSON: syntax error while parsing object - unexpected end of input"},
    {"empty_file", "", "bad.json:1:1", "not valid JSON"},
    {"missing_comma",  // reported at the start of the unexpected token, not at its closing quote
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\" \"parameters\": {}\n}", "bad.json:3:19",
     "not valid JSON: syntax error while parsing object - unexpected string literal; expected '}'"},
    {"control_character_in_string",  // a lexer error: at the offending character
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"bo\tom\"\n}", "bad.json:3:15",
     "not valid JSON: syntax error while parsing value - invalid string: control character U+0009 (HT) must be escaped"},
    {"number_overflow",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1e999, \"unit\": \"-\"}}}",
     "bad.json:5:20", "number out of the range of a double"},
    {"top_level_array", "[1, 2]", "bad.json:1:1", "at the top level, found array"},
    {"unknown_top_level_key",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"paramters\": {}\n}", "bad.json:4:3",
     "unknown key \"paramters\" (a parameter file has only: hydroid_parameter_file, model"},
    {"missing_version", "{\n  \"model\": \"boom\",\n  \"parameters\": {}\n}", "bad.json:1:1",
     "missing \"hydroid_parameter_file\": 1"},
    {"newer_version", "{\n  \"hydroid_parameter_file\": 2,\n  \"model\": \"boom\",\n  \"parameters\": {}\n}",
     "bad.json:2:29", "unsupported parameter file format version 2 (this hydroid reads version 1)"},
    {"version_as_string", "{\n  \"hydroid_parameter_file\": \"1\",\n  \"model\": \"boom\",\n  \"parameters\": {}\n}",
     "bad.json:2:29", "expected the integer 1 for \"hydroid_parameter_file\", found string"},
    {"missing_model", "{\n  \"hydroid_parameter_file\": 1,\n  \"parameters\": {}\n}", "bad.json:1:1",
     "missing \"model\""},
    {"empty_model", "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"\",\n  \"parameters\": {}\n}",
     "bad.json:3:12", "\"model\" is empty"},
    {"missing_parameters", "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\"\n}", "bad.json:1:1",
     "missing \"parameters\""},
    {"parameters_as_array", "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": []\n}",
     "bad.json:4:17", "for \"parameters\", found array"},
    {"missing_value",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"friction.coulomb_force\": {\"unit\": \"N\"}}}",
     "bad.json:5:31", "parameter 'friction.coulomb_force': missing \"value\""},
    {"value_is_string",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"friction.coulomb_force\": {\"value\": \"6000\", \"unit\": \"N\"}}}",
     "bad.json:5:41", "parameter 'friction.coulomb_force': expected a number for \"value\", found string"},
    {"value_is_null",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": null, \"unit\": \"N\"}}}",
     "bad.json:5:20", "parameter 'x': expected a number for \"value\", found null"},
    {"missing_unit",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1}}}",
     "bad.json:5:10", "parameter 'x': missing \"unit\""},
    {"unit_is_number",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1, \"unit\": 1}}}",
     "bad.json:5:31", "parameter 'x': expected a string for \"unit\", found number"},
    {"parameter_not_object",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": 40.5}}",
     "bad.json:5:10", "parameter 'x': expected an object {\"value\": ..., \"unit\": ...}, found number"},
    {"unknown_parameter_key",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1, \"unit\": \"-\", \"stderr\": 0.1}}}",
     "bad.json:5:36", "parameter 'x': unknown key \"stderr\" (allowed: value, unit, free, standard_error"},
    {"free_not_boolean",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1, \"unit\": \"-\", \"free\": \"yes\"}}}",
     "bad.json:5:44", "parameter 'x': expected true or false for \"free\", found string"},
    {"negative_standard_error",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1, \"unit\": \"-\", \"standard_error\": -0.5}}}",
     "bad.json:5:54", "parameter 'x': \"standard_error\" must be >= 0, found -0.5"},
    {"value_below_lower",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"valve.natural_frequency\": {\"value\": 2.5, \"unit\": \"rad/s\", \"lower\": 5, \"upper\": 300}}}",
     "bad.json:5:42", "parameter 'valve.natural_frequency': value 2.5 is outside its bounds [5, 300] rad/s"},
    {"value_above_upper",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 301, \"unit\": \"-\", \"upper\": 300}}}",
     "bad.json:5:20", "parameter 'x': value 301 is outside its bounds [-inf, 300]"},
    {"lower_above_upper",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 4, \"unit\": \"-\", \"lower\": 5, \"upper\": 3}}}",
     "bad.json:5:45", "parameter 'x': \"lower\" (5) is greater than \"upper\" (3)"},
    {"duplicate_parameter",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"x\": {\"value\": 1, \"unit\": \"-\"},\n    \"x\": {\"value\": 2, \"unit\": \"-\"}}}",
     "bad.json:6:5", "duplicate parameter 'x' (first given at line 5, column 5)"},
    {"duplicate_top_level_key",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"model\": \"arm\",\n  \"parameters\": {}\n}",
     "bad.json:4:3", "duplicate key \"model\" (first given at line 3, column 3)"},
    {"empty_parameter_name",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
     "    \"\": {\"value\": 1, \"unit\": \"-\"}}}",
     "bad.json:5:5", "empty parameter name"},
    {"effect_not_boolean",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"effects\": {\"coulomb_friction\": 1},\n"
     "  \"parameters\": {}\n}",
     "bad.json:4:35", "effect 'coulomb_friction': expected true or false, found number"},
    {"structure_not_a_string",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"structure\": {\"opening_interpolation\": 1},\n"
     "  \"parameters\": {}\n}",
     "bad.json:4:42", "structure option 'opening_interpolation': expected a string (the choice), found number"},
    {"dataset_bad_hash",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {},\n"
     "  \"datasets\": [{\"path\": \"a.csv\", \"sha256\": \"xyz\"}]\n}",
     "bad.json:5:44", "dataset 1: expected 64 lower-case hexadecimal digits for \"sha256\", found \"xyz\""},
    {"dataset_missing_path",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {},\n"
     "  \"datasets\": [{\"sha256\": \"" "0000000000000000000000000000000000000000000000000000000000000000" "\"}]\n}",
     "bad.json:5:16", "dataset 1: missing \"path\""},
    {"correlation_unknown_name",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\"x\": {\"value\": 1, \"unit\": \"-\"}},\n"
     "  \"correlation\": {\"names\": [\"x\", \"y\"], \"matrix\": [[1, 0], [0, 1]]}\n}",
     "bad.json:5:34", "correlation: 'y' is not a parameter of this file"},
    {"correlation_not_square",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\"x\": {\"value\": 1, \"unit\": \"-\"}},\n"
     "  \"correlation\": {\"names\": [\"x\"], \"matrix\": [[1, 0]]}\n}",
     "bad.json:5:46", "correlation: row 1: expected an array of 1 numbers, found 2 entries"},
    {"correlation_out_of_range",
     "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\"x\": {\"value\": 1, \"unit\": \"-\"}},\n"
     "  \"correlation\": {\"names\": [\"x\"], \"matrix\": [[1.5]]}\n}",
     "bad.json:5:47", "correlation: entry 1.5 is outside [-1, 1]"},
};

class BadParameterFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadParameterFile, IsRejectedNamingFileLineAndColumn) {
  const BadFile& bad = GetParam();
  try {
    parameter_set_from_text(bad.text, "bad.json");
    FAIL() << "accepted:\n" << bad.text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(std::string(bad.location) + ": ", 0), 0u) << what;
    EXPECT_THAT(what, HasSubstr(bad.message));
    EXPECT_EQ(e.where().file, "bad.json");
  }
}

INSTANTIATE_TEST_SUITE_P(AllCases, BadParameterFile, ::testing::ValuesIn(kBadFiles),
                         [](const ::testing::TestParamInfo<BadFile>& info) { return std::string(info.param.label); });

TEST(ParameterSetFile, ReadingNamesTheFileFromDisk) {
  TempDir dir;
  const std::string path = dir.file("boom.json");
  write_text(path, "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
                   "    \"friction.coulomb_force\": {\"value\": \"6000\", \"unit\": \"N\"}}}");
  try {
    read_parameter_set(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":5:41: parameter 'friction.coulomb_force': expected a number for "
                                           "\"value\", found string"));
  }
  try {
    read_parameter_set(dir.file("absent.json"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir.file("absent.json") + ": cannot open parameter file: No such file or directory"));
  }
}

TEST(ParameterSetFile, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes in UTF-8; the column of the bad value counts it as one character.
  const std::string text =
      "{\"hydroid_parameter_file\": 1, \"model\": \"b\xC3\xA9\", \"parameters\": {\"x\": {\"value\": true, \"unit\": \"-\"}}}";
  try {
    parameter_set_from_text(text, "u.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 1);
    EXPECT_EQ(e.where().column, static_cast<int>(text.find("true")));  // byte offset - 1 extra byte + 1 (1-based)
  }
}

TEST(ParameterSetFile, InMemoryJsonErrorsNameTheJsonPointer) {
  nlohmann::ordered_json j = to_json(example_set());
  j["parameters"]["friction.coulomb_force"]["value"] = std::numeric_limits<double>::infinity();
  try {
    parameter_set_from_json(j, "memory.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("memory.json: at /parameters/friction.coulomb_force/value: parameter "
                                    "'friction.coulomb_force': \"value\" is not finite (inf)"));
  }
  j = to_json(example_set());
  j["parameters"]["valve.natural_frequency"]["lower"] = std::nan("");
  EXPECT_THROW(parameter_set_from_json(j, "memory.json"), InputError);
}

// --- parameter tables ---------------------------------------------------------------------------

const ParameterInfo kTable[] = {
    {"valve.natural_frequency", "omega", "rad/s", 40.5, 5.0, 500.0, 40.5, "report valve dynamics",
     "natural frequency of the spool position response"},
    {"valve.damping_ratio", "eta", "-", 0.989, 0.05, 3.0, 0.989, "report valve dynamics", "damping ratio"},
    {"friction.viscous_coefficient", "b", "N s/m", 2.0e4, 0.0, 1.0e6, 1.0e4, "assumed", "viscous friction"},
    {"cylinder.piston_area", "A", "m^2", 7.85e-3, 1e-5, 1.0, 1e-3, "report", "piston area"},
};
constexpr std::size_t kTableRows = sizeof(kTable) / sizeof(kTable[0]);

TEST(ParameterTable, MakeParameterSetFillsDefaultsInTableOrder) {
  const ParameterSet set = make_parameter_set("boom", kTable, kTableRows);
  EXPECT_EQ(set.model, "boom");
  EXPECT_EQ(set.hydroid_version, HYDROID_VERSION);
  EXPECT_EQ(set.created.size(), 20u);
  ASSERT_EQ(set.parameters.size(), kTableRows);
  for (std::size_t i = 0; i < kTableRows; ++i) {
    EXPECT_EQ(set.parameters[i].name, kTable[i].name);
    EXPECT_EQ(set.parameters[i].value, kTable[i].default_value);
    EXPECT_EQ(set.parameters[i].unit, kTable[i].unit);
    EXPECT_EQ(set.parameters[i].lower, kTable[i].lower);
    EXPECT_EQ(set.parameters[i].upper, kTable[i].upper);
    EXPECT_EQ(set.parameters[i].description, kTable[i].description);
    EXPECT_FALSE(set.parameters[i].free);
  }
  EXPECT_NO_THROW(check_against_table(set, kTable, kTableRows));
  // The defaults are a valid file.
  const ParameterSet back = parameter_set_from_text(parameter_set_text(set), "defaults.json");
  expect_same_set(set, back);

  const ParameterInfo twice[] = {kTable[0], kTable[0]};
  EXPECT_THROW(make_parameter_set("boom", twice, 2), std::logic_error);
}

TEST(ParameterTable, CheckReportsUnknownNamesUnitsAndDomainWithLocations) {
  const std::string text =
      "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
      "    \"valve.natural_frequncy\": {\"value\": 40.5, \"unit\": \"rad/s\"},\n"
      "    \"valve.damping_ratio\": {\"value\": 0.9, \"unit\": \"%\"},\n"
      "    \"cylinder.piston_area\": {\"value\": 2.0, \"unit\": \"m^2\"},\n"
      "    \"friction.viscous_coefficient\": {\"value\": 2e4, \"unit\": \"N*s/m\"}}}";
  const ParameterSet set = parameter_set_from_text(text, "fits/boom.json");
  try {
    check_against_table(set, kTable, kTableRows);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("fits/boom.json:5:5: unknown parameter 'valve.natural_frequncy' for model 'boom' "
                                "(nearest known name: 'valve.natural_frequency')"));
    EXPECT_THAT(what, HasSubstr("fits/boom.json:6:5: parameter 'valve.damping_ratio': unit \"%\", but model 'boom' "
                                "expects \"-\""));
    EXPECT_THAT(what, HasSubstr("fits/boom.json:7:5: parameter 'cylinder.piston_area': value 2 is outside the "
                                "model's domain [1.0000000000000001e-05, 1] m^2"));
    // "N*s/m" is the table's "N s/m" spelled differently: not a problem.
    EXPECT_THAT(what, ::testing::Not(HasSubstr("viscous_coefficient")));
    EXPECT_EQ(e.where().line, 5);
  }
}

TEST(ParameterTable, UnitsAreNeverConverted) {
  // 2 bar written as 2 with unit "bar": rejected against a table in Pa, not silently scaled.
  const ParameterInfo table[] = {{"supply_pressure", "p_s", "Pa", 2e7, 0.0, 5e7, 1e7, "assumed", "supply pressure"}};
  const ParameterSet set = parameter_set_from_text(
      R"({"hydroid_parameter_file": 1, "model": "m", "parameters": {"supply_pressure": {"value": 200, "unit": "bar"}}})",
      "p.json");
  EXPECT_EQ(set.value("supply_pressure"), 200.0);
  try {
    check_against_table(set, table, 1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.json:1:60: parameter 'supply_pressure': unit \"bar\", but model 'm' expects "
                                    "\"Pa\" (parameter files are SI only and are not converted"));
  }
}

TEST(ParameterTable, SetsBuiltInMemoryAreCheckedNamingTheirSourcePath) {
  ParameterSet set = make_parameter_set("boom", kTable, kTableRows);
  set.source_path = "memory.json";
  set.set("valve.bandwidth", 1.0, "Hz");
  try {
    check_against_table(set, kTable, kTableRows);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("memory.json: unknown parameter 'valve.bandwidth'"));
  }
}

TEST(NearestName, PicksTheSmallestEditDistance) {
  EXPECT_EQ(nearest_name("coulomb_forse", {"static_force", "coulomb_force", "viscous_coefficient"}), "coulomb_force");
  EXPECT_EQ(nearest_name("x", {}), "");
}

}  // namespace
}  // namespace hydroid
