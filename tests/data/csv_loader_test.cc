// The data contract for CSV input: values, mapping, units to SI, sampling detection, and every
// kind of bad input reported with file:line:column and what was expected.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "ident/core/input_error.h"
#include "ident/data/experiment.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing_data::write_temp;

TEST(CsvLoader, ReadsCommentsHeaderAndValuesAndDetectsUniformSampling) {
  const std::string path = write_temp("plain.csv",
                                      "# recorded by hand\n#second comment\nt,u,x,pA,extra\n"
                                      "0,0.1,0.0,1e5,7\n0.001,0.2,+0.5,2.5e5,8\n0.002,-0.3,-1,3e5,9\n");
  const Experiment e = load_experiment(path);
  EXPECT_EQ(e.header_line, 3);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e.time[2], 0.002);
  EXPECT_TRUE(e.uniform_sampling);
  EXPECT_NEAR(e.sample_period, 0.001, 1e-15);  // (0.002 - 0) / 2 in binary: ulp-level error only
  ASSERT_NE(e.find("pA"), nullptr);
  EXPECT_EQ(e.find("pA")->values[1], 2.5e5);
  EXPECT_EQ(e.find("pA")->si_unit, "Pa");
  EXPECT_EQ(e.find("x")->values[1], 0.5);
  EXPECT_EQ(e.find("extra")->values[2], 9.0);  // non-standard columns are kept by name
  EXPECT_EQ(e.find("extra")->si_unit, "");
  EXPECT_EQ(e.find("pB"), nullptr);
  EXPECT_EQ(e.sha256.size(), 64u);
  EXPECT_EQ(e.time_column, "t");
}

TEST(CsvLoader, CrlfLineEndingsAndTrailingBlankLinesAreAccepted) {
  const Experiment e = load_experiment(write_temp("crlf.csv", "t,u\r\n0,1\r\n1,2\r\n\r\n"));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e.find("u")->values[1], 2.0);
}

TEST(CsvLoader, NonUniformSamplingIsAllowedButRefusedByMethodsThatNeedIt) {
  const std::string path = write_temp("nonuniform.csv", "t,u\n0,0\n0.001,1\n0.003,2\n");
  const Experiment e = load_experiment(path);
  EXPECT_FALSE(e.uniform_sampling);
  EXPECT_NEAR(e.sample_period, 0.0015, 1e-15);
  try {
    e.require_uniform_sampling("the FRF estimate");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path));
    EXPECT_THAT(error.what(), HasSubstr("the FRF estimate needs uniformly sampled data"));
    EXPECT_THAT(error.what(), HasSubstr("from 0.001 s to 0.002 s"));
  }
}

TEST(CsvLoader, SidecarUnitsAndColumnsConvertToSi) {
  const std::string path = write_temp("units.csv",
                                      "t_ms,p_chamber_1,pB,y,v,a,qA,theta,F,pS,u\n"
                                      "0,100,1,10,20,1,60,180,2,1,50\n"
                                      "1,50,0.5,-5,0,0,-6,-90,0,1,-50\n");
  write_temp("units.json", R"({"description": "units test", "rig": "none",
    "units": {"t_ms": "ms", "p_chamber_1": "bar", "pB": "MPa", "y": "mm", "v": "mm/s", "a": "g",
              "qA": "l/min", "theta": "deg", "F": "kN", "pS": "psi", "u": "%"},
    "columns": {"t_ms": "t", "p_chamber_1": "pA"},
    "noise": {"p_chamber_1": 0.02}})");
  const Experiment e = load_experiment(path);
  EXPECT_EQ(e.description, "units test");
  EXPECT_EQ(e.rig, "none");
  EXPECT_EQ(e.time_unit, "ms");
  EXPECT_EQ(e.time[1], 1e-3);
  // Exact conversion factors; products of two doubles, so compare to 1 ulp-scale relative 1e-15.
  auto near = [](double actual, double expected) { EXPECT_NEAR(actual, expected, 1e-15 * std::abs(expected)); };
  near(e.require("pA", "test")[0], 100e5);
  EXPECT_EQ(e.find("pA")->source_column, "p_chamber_1");
  EXPECT_EQ(e.find("pA")->file_unit, "bar");
  EXPECT_EQ(e.find("pA")->si_unit, "Pa");
  near(e.find("pA")->noise_std, 0.02e5);
  near(e.require("pB", "test")[1], 0.5e6);
  near(e.require("y", "test")[0], 0.010);
  near(e.require("v", "test")[0], 0.020);
  near(e.require("a", "test")[0], 9.80665);
  near(e.require("qA", "test")[0], 1e-3);  // 60 l/min = 1 l/s
  near(e.require("theta", "test")[1], -std::acos(-1.0) / 2);
  near(e.require("F", "test")[0], 2000.0);
  near(e.require("pS", "test")[0], 6894.757293168361);
  near(e.require("u", "test")[0], 0.5);
}

TEST(CsvLoader, AFirstColumnWithAnotherNameCanBeMappedToTime) {
  const std::string path = write_temp("time_named.csv", "time,u\n0,1\n0.5,2\n");
  LoadOptions options;
  options.column_map["time"] = "t";
  const Experiment e = load_experiment(path, options);
  EXPECT_EQ(e.time_column, "time");
  EXPECT_EQ(e.time[1], 0.5);
  ASSERT_EQ(e.signals.size(), 1u);
  EXPECT_EQ(e.signals[0].name, "u");
}

TEST(CsvLoader, OptionsOverrideTheSidecar) {
  const std::string path = write_temp("override.csv", "t,p1,p2\n0,1,2\n1,3,4\n");
  write_temp("override.json", R"({"units": {"p1": "bar"}, "columns": {"p1": "pA", "p2": "pB"}})");
  LoadOptions options;
  options.column_map["p1"] = "pS";
  options.units["p1"] = "kPa";
  const Experiment e = load_experiment(path, options);
  EXPECT_EQ(e.find("pA"), nullptr);
  EXPECT_EQ(e.find("pS")->values[1], 3000.0);
  EXPECT_EQ(e.find("pB")->values[1], 4.0);
}

// ---- bad input: one row per kind of violation ------------------------------------------------

struct BadCase {
  std::string name;        ///< test name and file stem
  std::string csv;         ///< file content ("<missing>" = do not create)
  std::string sidecar;     ///< "" = none
  std::map<std::string, std::string> map;
  std::map<std::string, std::string> units;
  std::string where;       ///< expected location suffix after the file name, e.g. ".csv:3:2: "
  std::vector<std::string> says;  ///< further substrings
};

std::ostream& operator<<(std::ostream& out, const BadCase& c) { return out << c.name; }

class CsvBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CsvBadInput, MessageNamesFileLineColumnAndWhatWasExpected) {
  const BadCase& c = GetParam();
  std::string path = (testing_data::temp_dir() / (c.name + ".csv")).string();
  if (c.csv != "<missing>") write_temp(c.name + ".csv", c.csv);
  if (!c.sidecar.empty()) write_temp(c.name + ".json", c.sidecar);
  LoadOptions options;
  options.column_map = c.map;
  options.units = c.units;
  try {
    load_experiment(path, options);
    FAIL() << "expected InputError for " << c.name;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_THAT(message, HasSubstr(c.name + c.where)) << message;
    for (const auto& part : c.says) EXPECT_THAT(message, HasSubstr(part)) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    DataContract, CsvBadInput,
    ::testing::Values(
        BadCase{"missing_file", "<missing>", "", {}, {}, ".csv: ", {"cannot open data file"}},
        BadCase{"empty_file", "", "", {}, {}, ".csv: ", {"empty file", "header row starting with 't'"}},
        BadCase{"only_comments", "# a\n# b\n", "", {}, {}, ".csv:2: ", {"no header row"}},
        BadCase{"numeric_first_row", "0,1\n1,2\n", "", {}, {}, ".csv:1:1: ", {"no header row", "'0,1'"}},
        BadCase{"first_column_not_t", "time,u\n0,1\n", "", {}, {}, ".csv:1:1: ",
                {"expected the first column to be 't'", "found 'time'", "--map time=t"}},
        BadCase{"duplicate_column", "t,u,u\n0,1,2\n", "", {}, {}, ".csv:1:3: ",
                {"duplicate column 'u' (also column 2)"}},
        BadCase{"empty_header_name", "t,,u\n0,1,2\n", "", {}, {}, ".csv:1:2: ", {"has no name"}},
        BadCase{"ragged_short", "t,u,x\n0,1,2\n1,2\n", "", {}, {}, ".csv:3:3: ",
                {"ragged row: expected 3 fields", "found 2"}},
        BadCase{"ragged_long", "# c\nt,u\n0,1\n1,2,3\n", "", {}, {}, ".csv:4:3: ",
                {"expected 2 fields (as in the header, line 2), found 3"}},
        BadCase{"non_numeric", "t,u\n0,1\n1,abc\n", "", {}, {}, ".csv:3:2: ",
                {"expected a number in column 'u', found 'abc'"}},
        BadCase{"trailing_garbage", "t,u\n0,1.5x\n", "", {}, {}, ".csv:2:2: ", {"found '1.5x'"}},
        BadCase{"empty_cell", "t,u\n0,\n1,2\n", "", {}, {}, ".csv:2:2: ", {"empty cell in column 'u'"}},
        BadCase{"nan_cell", "t,u,x\n0,1,nan\n", "", {}, {}, ".csv:2:3: ", {"non-finite value 'nan'"}},
        BadCase{"inf_cell", "t,u\n0,1\n1,-inf\n", "", {}, {}, ".csv:3:2: ", {"non-finite value '-inf'"}},
        BadCase{"out_of_range", "t,u\n0,1e999\n", "", {}, {}, ".csv:2:2: ", {"out of range '1e999'"}},
        BadCase{"comment_after_header", "t,u\n0,1\n# late\n", "", {}, {}, ".csv:3:1: ",
                {"allowed only before the header"}},
        BadCase{"time_not_increasing", "t,u\n0,1\n0.1,1\n0.1,2\n", "", {}, {}, ".csv:4:1: ",
                {"time not strictly increasing", "t = 0.1 s after t = 0.1 s on line 3"}},
        BadCase{"time_decreasing", "t,u\n0,1\n0.2,1\n0.1,2\n", "", {}, {}, ".csv:4:1: ",
                {"t = 0.1 s after t = 0.2 s"}},
        BadCase{"one_row", "t,u\n0,1\n", "", {}, {}, ".csv:1: ", {"at least 2 samples", "found 1"}},
        BadCase{"unknown_unit", "t,p1\n0,1\n1,2\n", "{\n  \"units\": {\n    \"p1\": \"furlong\"\n  }\n}",
                {}, {}, ".json:3:5: ", {"unknown unit 'furlong'", "column 'p1'", "bar"}},
        BadCase{"unknown_unit_option", "t,p1\n0,1\n1,2\n", "", {}, {{"p1", "stone"}}, ".csv:1: ",
                {"--unit p1=stone", "unknown unit 'stone'"}},
        BadCase{"time_unit_wrong_dimension", "t,u\n0,1\n1,2\n", "{\"units\": {\"t\": \"bar\"}}", {}, {},
                ".json:1:12: ", {"unit 'bar' (Pa) does not fit the time column 't'", "needs a unit of s"}},
        BadCase{"bad_json", "t,u\n0,1\n1,2\n", "{\n  \"units\": {\"u\": \"1\",}\n}", {}, {}, ".json:2:",
                {"sidecar is not valid JSON", "syntax error while parsing object key"}},
        BadCase{"sidecar_not_object", "t,u\n0,1\n1,2\n", "[1, 2]", {}, {}, ".json:1:1: ", {"expected a JSON object"}},
        BadCase{"sidecar_unknown_key", "t,u\n0,1\n1,2\n", "{\"unit\": {}}", {}, {}, ".json:1:2: ",
                {"unknown key \"unit\""}},
        BadCase{"sidecar_wrong_type", "t,u\n0,1\n1,2\n", "{\"columns\": {\"u\": 3}}", {}, {}, ".json:1:14: ",
                {"must be a non-empty string"}},
        BadCase{"map_missing_column_sidecar", "t,u\n0,1\n1,2\n", "{\"columns\":\n  {\"p_chamber_1\": \"pA\"}}", {},
                {}, ".json:2:4: ", {"key 'p_chamber_1' names no column", "its columns are: t, u"}},
        BadCase{"map_missing_column_option", "t,u\n0,1\n1,2\n", "", {{"p9", "pA"}}, {}, ".csv:1: ",
                {"--map p9=pA", "key 'p9' names no column"}},
        BadCase{"noise_missing_column", "t,u\n0,1\n1,2\n", "{\"noise\": {\"q\": 1}}", {}, {}, ".json:1:12: ",
                {"\"noise\": key 'q' names no column"}},
        BadCase{"duplicate_after_mapping", "t,p1,pA\n0,1,2\n1,2,3\n", "{\"columns\": {\"p1\": \"pA\"}}", {}, {},
                ".csv:1:3: ", {"both give signal 'pA'"}}));

TEST(CsvLoader, RequireNamesFileSignalAndWhoNeedsIt) {
  const std::string path = write_temp("require.csv", "# c\nt,u,pA\n0,1,2\n1,2,3\n");
  const Experiment e = load_experiment(path);
  try {
    e.require("pB", "the cylinder model");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("require.csv:2: "));
    EXPECT_THAT(error.what(), HasSubstr("signal 'pB' (pressure in chamber / port B [Pa]) is needed by the cylinder model"));
    EXPECT_THAT(error.what(), HasSubstr("the file has: t, u, pA"));
    EXPECT_THAT(error.what(), HasSubstr("--map COLUMN=pB"));
  }
}

TEST(CsvLoader, AStandardNameReservesItsUnitOnlyWhereAModelBindsIt) {
  // A two-tank level record: `y` is a level sensor's voltage. It loads in volts; only a model that
  // reads y as a position refuses it, naming the column, its unit and who reads it.
  const std::string path = write_temp("level.csv", "t,y,theta\n0,1.5,2\n1,2.5,3\n");
  write_temp("level.json", "{\"units\": {\"y\": \"V\", \"theta\": \"mm\"}}");
  const Experiment e = load_experiment(path);
  ASSERT_NE(e.find("y"), nullptr);
  EXPECT_EQ(e.find("y")->si_unit, "V");
  EXPECT_EQ(e.find("theta")->si_unit, "m");
  EXPECT_DOUBLE_EQ(e.find("theta")->values[1], 3e-3);
  EXPECT_EQ(e.require_any_unit("y", "an FRF").size(), 2u);
  try {
    e.require("y", "system actuator (fitted signal, configuration fit.json /signals/y)");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("level.csv:1: "));
    EXPECT_THAT(error.what(), HasSubstr("signal 'y' (column 'y', unit 'V' = V) is read by system actuator "
                                        "(fitted signal, configuration fit.json /signals/y) as actuator (piston or "
                                        "table) position [m], which needs a unit of m"));
  }
  EXPECT_THROW(e.bind("theta", "the boom"), InputError);
  EXPECT_EQ(e.bind("missing", "the boom"), nullptr);
}

TEST(CsvLoader, ADirectoryIsNotADataFile) {
  const auto dir = testing_data::temp_dir() / "folder.csv";
  std::filesystem::create_directories(dir);
  try {
    load_experiment(dir.string());
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("folder.csv: is a directory; expected a data file"));
  }
}

TEST(CsvLoader, UnknownExtensionIsRefused) {
  const std::string path = write_temp("data.xlsx", "t,u\n0,1\n");
  try {
    load_experiment(path);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("data.xlsx: unknown data file type '.xlsx'"));
  }
}

TEST(ParseAssignment, SplitsAtTheFirstEqualsAndRefusesMalformedText) {
  std::map<std::string, std::string> into;
  parse_assignment("--map", "p_chamber_1=pA", into);
  EXPECT_EQ(into.at("p_chamber_1"), "pA");
  EXPECT_THROW(parse_assignment("--map", "p_chamber_1", into), InputError);
  EXPECT_THROW(parse_assignment("--unit", "=bar", into), InputError);
  EXPECT_THROW(parse_assignment("--unit", "p=", into), InputError);
}

}  // namespace
}  // namespace hydroid
