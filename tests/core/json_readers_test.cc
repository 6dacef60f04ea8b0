// Every JSON file kind hydroid reads (parameter files, fit configurations, dataset sidecars,
// generate specs) goes through ident/core/json_document.h. Through each reader and through the
// command line: nesting far beyond the limit (it overflowed the stack before: issue 16), a number
// beyond a double and a key holding a NUL are located input errors (exit code 2), never a crash or an
// "internal error".

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "ident/core/input_error.h"
#include "ident/core/json_document.h"
#include "ident/data/sidecar.h"
#include "ident/fit/fit_config.h"
#include "ident/generate/generate_spec.h"
#include "ident/params/parameter_set.h"
#include "tests/data/temp_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using fit::parse_fit_config;
using test_support::run_hydroid;
using testing_data::input_error_message;
using testing_data::temp_dir;
using testing_data::write_temp;

// A text nesting `levels` repetitions of `open` (and of the matching `close`) between `prefix` and
// `suffix`, with the column where nesting level 257 opens (counted here by brackets alone: the
// templates hold no brackets inside strings and only ASCII, so bytes are characters).
struct Deep {
  std::string text;
  int column_of_level_257 = 0;
};
Deep deep(const std::string& prefix, const std::string& open, const std::string& inner, const std::string& close,
          int levels, const std::string& suffix) {
  Deep d;
  d.text = prefix;
  for (int i = 0; i < levels; ++i) d.text += open;
  d.text += inner;
  for (int i = 0; i < levels; ++i) d.text += close;
  d.text += suffix;
  int depth = 0;
  for (std::size_t i = 0; i < d.text.size() && d.column_of_level_257 == 0; ++i) {
    const char c = d.text[i];
    if (c == '{' || c == '[') ++depth;
    if (c == '}' || c == ']') --depth;
    if (depth == kMaxJsonNesting + 1) d.column_of_level_257 = static_cast<int>(i) + 1;
  }
  return d;
}

std::string deep_message(const std::string& file, const Deep& d, const std::string& kind) {
  return file + ":1:" + std::to_string(d.column_of_level_257) + ": " + kind +
         ": objects and arrays nest deeper than 256 levels here";
}

// --- parameter files ------------------------------------------------------------------------------

const std::string kParameterPrefix = R"({"hydroid_parameter_file": 1, "model": "boom", "parameters": {}, )";

Deep deep_parameter_file() {
  return deep(kParameterPrefix + R"("fit_configuration": )", "[", "1", "]", 50000, "}");
}

TEST(ParameterFileJson, FiftyThousandLevelsAreALocatedError) {
  const Deep d = deep_parameter_file();
  EXPECT_THAT(input_error_message([&] { parameter_set_from_text(d.text, "p.json"); }),
              StartsWith(deep_message("p.json", d, "parameter file")));
}

TEST(ParameterFileJson, AKeyWithANulIsNamedInFull) {
  EXPECT_THAT(input_error_message([&] { parameter_set_from_text(kParameterPrefix + R"("x\u0000y": 1})", "p.json"); }),
              HasSubstr("p.json:1:66: unknown key \"x\\u0000y\" (a parameter file has only: hydroid_parameter_file"));
}

// --- fit configurations ---------------------------------------------------------------------------

TEST(FitConfigurationJson, FiftyThousandLevelsAreALocatedError) {
  const Deep d = deep(R"({"model": "friction_force_balance", "options": )", R"({"a": )", "1", "}", 50000, "}");
  EXPECT_THAT(input_error_message([&] { parse_fit_config(d.text, "cfg.json"); }),
              StartsWith(deep_message("cfg.json", d, "fit configuration")));
}

TEST(FitConfigurationJson, ANumberBeyondADoubleIsLocated) {
  const std::string text =
      "{\"model\": \"friction_force_balance\",\n \"experiments\": [],\n \"free\": {\"static_force\": {\"start\": 1e400}}}";
  EXPECT_THAT(input_error_message([&] { parse_fit_config(text, "cfg.json"); }),
              StartsWith("cfg.json:3:37: number out of the range of a double (1e400)"));
}

TEST(FitConfigurationJson, AKeyWithANulIsNamedInFull) {
  EXPECT_THAT(input_error_message([&] { parse_fit_config(R"({"mo\u0000del": "x"})", "cfg.json"); }),
              HasSubstr("cfg.json:1:17: at /mo\\u0000del: unknown key \"mo\\u0000del\" (did you mean \"model\"?); "
                        "expected one of: model"));
}

TEST(FitConfigurationJson, ARepeatedKeyIsAnError) {
  // nlohmann would keep the second "model" silently.
  EXPECT_THAT(input_error_message([&] { parse_fit_config("{\"model\": \"a\",\n \"model\": \"b\"}", "cfg.json"); }),
              StartsWith("cfg.json:2:2: duplicate key \"model\" (first given at line 1, column 2)"));
}

// --- dataset sidecars -----------------------------------------------------------------------------

Deep deep_sidecar() { return deep(R"({"notes": "n", "derive": )", "[", "1", "]", 50000, "}"); }

TEST(SidecarJson, FiftyThousandLevelsAreALocatedError) {
  const Deep d = deep_sidecar();
  const std::string path = write_temp("deep_sidecar.json", d.text);
  EXPECT_THAT(input_error_message([&] { read_sidecar(path); }), StartsWith(deep_message(path, d, "sidecar")));
}

TEST(SidecarJson, ANumberBeyondADoubleIsLocated) {
  const std::string path = write_temp("big_noise.json", R"({"noise": {"u": 1e400}})");
  EXPECT_THAT(input_error_message([&] { read_sidecar(path); }),
              StartsWith(path + ":1:17: number out of the range of a double (1e400)"));
}

TEST(SidecarJson, ColumnsCountUtf8Characters) {
  // "Prüfstand – Ölbremse": 20 characters in 24 bytes; the key "u" is character 51 of the line (55 in bytes).
  const std::string path = write_temp(
      "utf8.json", "{\"description\": \"Pr\xC3\xBC" "fstand \xE2\x80\x93 \xC3\x96lbremse\", \"noise\": {\"u\": -1}}");
  EXPECT_THAT(input_error_message([&] { read_sidecar(path); }),
              StartsWith(path + ":1:51: sidecar: \"noise\" entry \"u\" must be a number >= 0"));
  const std::string broken = write_temp("utf8_broken.json", "{\"notes\": \"\xC3\x96l\",, \"x\": 1}");
  EXPECT_THAT(input_error_message([&] { read_sidecar(broken); }),
              StartsWith(broken + ":1:16: sidecar is not valid JSON: syntax error while parsing object key"));
}

TEST(SidecarJson, AKeyWithANulIsNamedInFull) {
  const std::string path = write_temp("nul.json", R"({"no\u0000ise": {}})");
  EXPECT_THAT(input_error_message([&] { read_sidecar(path); }),
              StartsWith(path + ":1:2: sidecar: unknown key \"no\\u0000ise\"; expected description, rig"));
}

// --- generate specs -------------------------------------------------------------------------------

const std::string kSpecPrefix =
    R"({"name": "deep", "system": "boom", "duration": 1, "sample_rate": 100, "seed": 1, "inputs": {"u": )";

Deep deep_generate_spec() {
  // A "sum" whose first term is a "sum" ..., 20 000 deep (two containers per level: the object and
  // its "terms" array).
  return deep(kSpecPrefix, R"({"type": "sum", "terms": [)", R"({"type": "constant", "value": 0})", "]}", 20000, "}}");
}

TEST(GenerateSpecJson, SumsNestedTwentyThousandDeepAreALocatedError) {
  const Deep d = deep_generate_spec();
  EXPECT_THAT(input_error_message([&] { parse_generate_spec(d.text, "spec.json"); }),
              StartsWith(deep_message("spec.json", d, "generate spec")));
}

TEST(GenerateSpecJson, AKeyWithANulIsNamedInFull) {
  EXPECT_THAT(input_error_message([&] { parse_generate_spec(R"({"se\u0000ed": 1})", "spec.json"); }),
              StartsWith("spec.json:1:2: unknown key 'se\\u0000ed' in generate spec; expected one of: name"));
}

// --- the command line: exit code 2 and the located message ----------------------------------------

TEST(JsonReadersCommandLine, DeepFilesAreInputErrorsOfEveryCommand) {
  const Deep params = deep_parameter_file();
  const std::string params_path = write_temp("deep.params.json", params.text);
  for (const std::string& command :
       {"export --format json " + params_path, "simulate " + params_path + " --input " + write_temp("plain.csv", "t,u\n0,1\n1,2\n") + " -o " +
            (temp_dir() / "sim.csv").string()}) {
    const auto run = run_hydroid(command);
    EXPECT_EQ(run.code, 2) << command << "\n" << run.output.substr(0, 400);
    EXPECT_THAT(run.output, HasSubstr(deep_message(params_path, params, "parameter file"))) << command;
  }

  const Deep config = deep(R"({"model": "friction_force_balance", "options": )", R"({"a": )", "1", "}", 50000, "}");
  const std::string config_path = write_temp("deep_config.json", config.text);
  auto run = run_hydroid("fit " + config_path);
  EXPECT_EQ(run.code, 2) << run.output.substr(0, 400);
  EXPECT_THAT(run.output, HasSubstr(deep_message(config_path, config, "fit configuration")));

  const Deep spec = deep_generate_spec();
  const std::string spec_path = write_temp("deep_spec.json", spec.text);
  run = run_hydroid("generate " + spec_path + " -o " + temp_dir().string());
  EXPECT_EQ(run.code, 2) << run.output.substr(0, 400);
  EXPECT_THAT(run.output, HasSubstr(deep_message(spec_path, spec, "generate spec")));

  const Deep sidecar = deep_sidecar();
  const std::string csv = write_temp("deep_data.csv", "t,u\n0,1\n1,2\n");
  const std::string sidecar_path = write_temp("deep_data.json", sidecar.text);
  run = run_hydroid("inspect " + csv);
  EXPECT_EQ(run.code, 2) << run.output.substr(0, 400);
  EXPECT_THAT(run.output, HasSubstr(deep_message(sidecar_path, sidecar, "sidecar")));
}

TEST(JsonReadersCommandLine, ANumberBeyondADoubleInAConfigurationIsAnInputError) {
  // It was "internal error: [json.exception.out_of_range.406] ..." with exit code 3.
  const std::string path =
      write_temp("big.json", "{\"model\": \"friction_force_balance\",\n \"free\": {\"static_force\": {\"lower\": -1e400}}}");
  const auto run = run_hydroid("fit " + path);
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr(path + ":2:37: number out of the range of a double (-1e400)"));
  EXPECT_THAT(run.output, ::testing::Not(HasSubstr("json.exception")));
}

}  // namespace
}  // namespace hydroid
