// Export of parameter files: the MATLAB script (structure of every line, exact values, sanitised
// identifiers, and evaluated in Octave when octave-cli is installed), the Modelica record (checked
// by a small structural parser: record/end names, one declaration per line, numbers read back to
// the exact doubles, units in Modelica syntax), and `hydroid export` on the command line (exit
// codes, --force, stdout).

#include "ident/export/export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/params/parameter_set.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("hydroid_export_" + std::string(info->test_suite_name()) + "_" +
                                         info->name() + "_" + std::to_string(::getpid()));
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

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool bit_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

ParameterSet example_set() {
  ParameterSet set;
  set.model = "boom";
  set.hydroid_version = "0.1.0";
  set.created = "2026-12-12T21:00:00Z";
  set.source_path = "fits/boom.json";
  set.effects = {{"coulomb_friction", true}, {"transport_delay", false}};
  set.datasets = {{"datasets/boom_step.csv", std::string(64, 'b')}};
  auto add = [&set](const std::string& name, double value, const std::string& unit, bool free,
                    std::optional<double> se, const std::string& description) {
    Parameter p;
    p.name = name;
    p.value = value;
    p.unit = unit;
    p.free = free;
    p.standard_error = se;
    p.description = description;
    set.parameters.push_back(p);
  };
  add("valve.natural_frequency", 40.5, "rad/s", true, 0.3, "natural frequency of the spool response");
  add("valve.damping_ratio", 0.989, "-", false, std::nullopt, "damping ratio of the spool response");
  add("friction.coulomb_force", 6.0e3 / 7.0, "N", true, 12.25, "Coulomb (sliding) friction force");
  add("friction.viscous_coefficient", 2.0e4, "N s/m", true, 150.0, "viscous friction coefficient");
  add("hose.flow_volume", 1.0e-4 / 3.0, "m^3/s", false, std::nullopt, "");
  add("valve.flow_coefficient", 1.234e-7, "m^3/(s Pa^0.5)", true, 1e-9, "K_v");
  add("payload_mass", 350.0, "kg", false, std::nullopt, "mass of the payload \"as weighed\"");
  return set;
}

// example_set under a model name that is no registered system: the command reads files through
// check_parameter_set, which holds a boom file to the boom's table (tests/apps/bad_input_test.cc).
ParameterSet sketch_set() {
  ParameterSet set = example_set();
  set.model = "boom_sketch";
  return set;
}

// A set whose names need sanitising in both languages.
ParameterSet awkward_set() {
  ParameterSet set;
  set.model = "excavator arm";
  set.effects = {{"end-stop damping", true}};
  const std::vector<std::string> names = {
      "2nd-stage.flow gain",         // leading digit, '-', ' '
      "valve.end",                   // keyword in MATLAB and Modelica
      "valve.a-b",                   // collides with the next one after sanitising
      "valve.a_b",
      "cylinder.piston.area",        // second dot
      "ventil.d\xC3\xA4mpfung",      // "dämpfung": a non-ASCII letter
      "friction.a_very_long_parameter_name_that_goes_on_and_on_beyond_sixty_three_characters_x",
      "friction.a_very_long_parameter_name_that_goes_on_and_on_beyond_sixty_three_characters_y",
      "model",                       // the model's own, a Modelica keyword
      "_private",                    // leading underscore
  };
  double v = 1.0;
  for (const auto& n : names) set.set(n, v += 0.125, "-");
  return set;
}

// --- MATLAB ---------------------------------------------------------------------------------------

struct MatlabAssignment {
  std::string target;  ///< "valve.natural_frequency"
  std::string value;   ///< literal as written
  std::string comment;
};

const std::set<std::string> kMatlabReserved = {"break",   "case",     "catch",      "classdef", "continue",
                                               "else",    "elseif",   "end",        "for",      "function",
                                               "global",  "if",       "otherwise",  "parfor",   "persistent",
                                               "return",  "spmd",     "switch",     "try",      "while",
                                               "do",      "until",    "endfor",     "endif",    "endwhile",
                                               "unwind_protect", "end_try_catch", "endfunction", "endswitch"};

// Every line is blank, a comment, or `struct.field = literal;` with an optional trailing comment.
std::vector<MatlabAssignment> parse_matlab(const std::string& script) {
  static const std::regex assignment(
      R"(^([A-Za-z][A-Za-z0-9_]*)\.([A-Za-z][A-Za-z0-9_]*) = (true|false|-?[0-9]+(\.[0-9]+)?(e[-+][0-9]+)?|-?inf|nan);(  % (.*))?$)");
  std::vector<MatlabAssignment> out;
  for (const auto& line : lines_of(script)) {
    if (line.empty() || line.rfind("% ", 0) == 0) {
      EXPECT_NE(line, "%{") << "would open a block comment";
      continue;
    }
    std::smatch m;
    EXPECT_TRUE(std::regex_match(line, m, assignment)) << "not a struct-field assignment: " << line;
    if (m.empty()) continue;
    for (const std::string& id : {m[1].str(), m[2].str()}) {
      EXPECT_LE(id.size(), 63u) << line;
      EXPECT_EQ(kMatlabReserved.count(id), 0u) << "keyword as identifier: " << line;
    }
    out.push_back({m[1].str() + "." + m[2].str(), m[3].str(), m[7].str()});
  }
  return out;
}

std::map<std::string, MatlabAssignment> by_target(const std::vector<MatlabAssignment>& list) {
  std::map<std::string, MatlabAssignment> out;
  for (const auto& a : list) EXPECT_TRUE(out.emplace(a.target, a).second) << "assigned twice: " << a.target;
  return out;
}

TEST(MatlabExport, AssignsEveryParameterAndEffectWithExactValues) {
  const ParameterSet set = example_set();
  const std::string script = export_matlab(set);
  const auto assignments = by_target(parse_matlab(script));
  EXPECT_EQ(assignments.size(), set.parameters.size() + set.effects.size());

  EXPECT_THAT(script, HasSubstr("valve.natural_frequency = 40.5;  % rad/s, \xC2\xB1 0.3 (fitted)\n"));
  EXPECT_THAT(script, HasSubstr("valve.damping_ratio = 0.98899999999999999;  % - (fixed)\n"));
  EXPECT_THAT(script, HasSubstr("boom.payload_mass = 350;  % kg (fixed)\n"));  // no dot: the model's struct
  EXPECT_THAT(script, HasSubstr("effects.coulomb_friction = true;\n"));
  EXPECT_THAT(script, HasSubstr("effects.transport_delay = false;\n"));
  // Provenance header.
  EXPECT_THAT(script, HasSubstr("% exported by hydroid " HYDROID_VERSION " from fits/boom.json\n"));
  EXPECT_THAT(script, HasSubstr("% parameter file written by hydroid 0.1.0 at 2026-12-12T21:00:00Z\n"));
  EXPECT_THAT(script, HasSubstr("% dataset: datasets/boom_step.csv (sha256 " + std::string(64, 'b') + ")\n"));
  // Grouped by component: the two valve lines follow each other.
  EXPECT_LT(script.find("% valve\n"), script.find("valve.natural_frequency ="));

  for (const auto& p : set.parameters) {
    const std::string target = p.name.find('.') == std::string::npos ? "boom." + p.name : p.name;
    ASSERT_EQ(assignments.count(target), 1u) << target;
    EXPECT_TRUE(bit_equal(std::strtod(assignments.at(target).value.c_str(), nullptr), p.value))
        << target << " written as " << assignments.at(target).value;
  }
}

TEST(MatlabExport, SanitisesIdentifiersAndKeepsOriginalNamesInComments) {
  EXPECT_EQ(matlab_identifier("natural_frequency"), "natural_frequency");
  EXPECT_EQ(matlab_identifier("2nd-stage"), "x2nd_stage");
  EXPECT_EQ(matlab_identifier("flow gain"), "flow_gain");
  EXPECT_EQ(matlab_identifier("end"), "end_");
  EXPECT_EQ(matlab_identifier("d\xC3\xA4mpfung"), "d_mpfung");
  EXPECT_EQ(matlab_identifier(""), "x");
  EXPECT_EQ(matlab_identifier(std::string(100, 'a')).size(), 63u);

  const ParameterSet set = awkward_set();
  const std::string script = export_matlab(set);
  const auto assignments = by_target(parse_matlab(script));  // every line valid, no duplicates
  EXPECT_EQ(assignments.size(), set.parameters.size() + set.effects.size());
  EXPECT_EQ(assignments.count("x2nd_stage.flow_gain"), 1u);
  EXPECT_EQ(assignments.count("valve.end_"), 1u);
  EXPECT_EQ(assignments.count("valve.a_b"), 1u);
  EXPECT_EQ(assignments.count("valve.a_b_2"), 1u);  // collision resolved
  EXPECT_EQ(assignments.count("cylinder.piston_area"), 1u);
  EXPECT_EQ(assignments.count("excavator_arm.model"), 1u);
  EXPECT_EQ(assignments.count("effects.end_stop_damping"), 1u);
  EXPECT_THAT(assignments.at("valve.a_b_2").comment, HasSubstr("[parameter 'valve.a_b']"));
  EXPECT_THAT(assignments.at("x2nd_stage.flow_gain").comment, HasSubstr("[parameter '2nd-stage.flow gain']"));
}

TEST(Export, StructureOptionsAsTextInBothLanguages) {
  // What a fit with "opening_interpolation": "linear" writes: simulators get the model's form too.
  ParameterSet set = example_set();
  set.structure = {{"opening_interpolation", "linear"}};
  EXPECT_THAT(export_matlab(set), HasSubstr("\n% structure (choices of the model's form)\n"
                                            "structure.opening_interpolation = 'linear';\n"));
  EXPECT_THAT(export_modelica(set), HasSubstr("  // structure (choices of the model's form)\n"
                                              "  parameter String opening_interpolation = \"linear\" "
                                              "\"structure option opening_interpolation\";\n"));
  set.structure = {{"odd name", "it's"}};  // sanitised identifier, quote doubled in MATLAB
  EXPECT_THAT(export_matlab(set), HasSubstr("structure.odd_name = 'it''s';  % structure option 'odd name'\n"));
}

bool octave_available() { return std::system("command -v octave-cli > /dev/null 2>&1") == 0; }

// Runs octave-cli on `code`; returns its standard output.
std::string run_octave(const std::string& code, const TempDir& dir) {
  const std::string code_file = dir.file("check.m");
  write_text(code_file, code);
  const std::string command = "octave-cli --quiet --norc --no-window-system " + code_file + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

TEST(MatlabExport, EvaluatesInOctaveToTheExactValues) {
  if (!octave_available()) GTEST_SKIP() << "octave-cli not installed: MATLAB export not executed";
  TempDir dir;
  const ParameterSet set = example_set();
  const std::string script = dir.file("boom_parameters.m");
  write_text(script, export_matlab(set));
  const std::string out = run_octave(
      "source('" + script + "');\n"
      "printf('w=%.17g\\n', valve.natural_frequency);\n"
      "printf('f=%.17g\\n', friction.coulomb_force);\n"
      "printf('m=%.17g\\n', boom.payload_mass);\n"
      "printf('c=%d\\n', effects.coulomb_friction);\n"
      "printf('t=%d\\n', effects.transport_delay);\n",
      dir);
  char expected_f[40];
  std::snprintf(expected_f, sizeof expected_f, "f=%.17g\n", set.value("friction.coulomb_force"));
  EXPECT_THAT(out, HasSubstr("w=40.5\n"));
  EXPECT_THAT(out, HasSubstr(expected_f));
  EXPECT_THAT(out, HasSubstr("m=350\n"));
  EXPECT_THAT(out, HasSubstr("c=1\n"));
  EXPECT_THAT(out, HasSubstr("t=0\n"));

  const std::string awkward = dir.file("awkward.m");
  write_text(awkward, export_matlab(awkward_set()));
  const std::string out2 = run_octave("source('" + awkward + "');\nprintf('v=%.17g\\n', valve.a_b_2);\n", dir);
  EXPECT_THAT(out2, HasSubstr("v=1.5\n")) << out2;  // "valve.a_b" is the 4th parameter: 1 + 4 * 0.125
}

// --- Modelica -------------------------------------------------------------------------------------

struct ModelicaDeclaration {
  std::string type;  ///< Real or Boolean
  std::string name;
  std::string unit;  ///< empty if no unit modifier
  std::string value;
  std::string description;
};

struct ModelicaRecord {
  std::string name;
  std::vector<ModelicaDeclaration> declarations;
};

const std::set<std::string> kModelicaReserved = {
    "algorithm", "and", "annotation", "block", "break", "class", "connect", "connector", "constant",
    "constrainedby", "der", "discrete", "each", "else", "elseif", "elsewhen", "encapsulated", "end",
    "enumeration", "equation", "expandable", "extends", "external", "false", "final", "flow", "for",
    "function", "if", "import", "impure", "in", "initial", "inner", "input", "loop", "model", "not",
    "operator", "or", "outer", "output", "package", "parameter", "partial", "protected", "public", "pure",
    "record", "redeclare", "replaceable", "return", "stream", "then", "true", "type", "when", "while", "within"};

// A deliberately small parser for what export_modelica may write; anything else is a failure.
ModelicaRecord parse_modelica(const std::string& text) {
  static const std::string ident = R"([A-Za-z_][A-Za-z0-9_]*)";
  static const std::string string_literal = R"re("((?:[^"\\]|\\.)*)")re";
  static const std::regex header("^record (" + ident + ")( " + string_literal + ")?$");
  static const std::regex extends_line(R"(^  extends Modelica\.Icons\.Record;$)");
  static const std::regex comment(R"(^  // .*$)");
  // Modelica real literal (§2.4.1): UNSIGNED_NUMBER, optionally negated.
  static const std::regex declaration("^  parameter (Real|Boolean) (" + ident + R"re()(\(unit="([^"]*)"\))? = )re" +
                                      R"re((true|false|-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?) )re" + string_literal +
                                      ";$");
  static const std::regex footer("^end (" + ident + ");$");
  // Modelica unit expression (§19.1): factors [A-Za-z]+ with optional integer exponent joined by
  // '.', at most one '/' followed by one factor or a parenthesised product; or "1".
  static const std::string factor = R"([A-Za-z]+(-?[0-9]+)?)";
  static const std::string factors = factor + R"((\.)" + factor + ")*";
  static const std::regex unit("^(1|" + factors + ")(/(" + factor + R"(|\()" + factors + R"(\)))?$)");

  ModelicaRecord record;
  const auto lines = lines_of(text);
  EXPECT_GE(lines.size(), 3u);
  if (lines.size() < 3) return record;
  std::smatch m;
  EXPECT_TRUE(std::regex_match(lines.front(), m, header)) << lines.front();
  record.name = m.empty() ? "" : m[1].str();
  EXPECT_TRUE(std::regex_match(lines[1], extends_line)) << lines[1];
  EXPECT_TRUE(std::regex_match(lines.back(), m, footer)) << lines.back();
  EXPECT_EQ(m.empty() ? "" : m[1].str(), record.name) << "record and end names differ";
  std::set<std::string> names;
  for (std::size_t i = 2; i + 1 < lines.size(); ++i) {
    if (std::regex_match(lines[i], comment)) continue;
    EXPECT_TRUE(std::regex_match(lines[i], m, declaration)) << "not a parameter declaration: " << lines[i];
    if (m.empty()) continue;
    ModelicaDeclaration d{m[1].str(), m[2].str(), m[4].str(), m[5].str(), m[8].str()};
    EXPECT_EQ(kModelicaReserved.count(d.name), 0u) << "keyword as identifier: " << lines[i];
    EXPECT_TRUE(names.insert(d.name).second) << "declared twice: " << d.name;
    if (d.type == "Boolean") {
      EXPECT_TRUE(d.value == "true" || d.value == "false") << lines[i];
      EXPECT_TRUE(d.unit.empty()) << lines[i];
    } else {
      EXPECT_TRUE(d.value != "true" && d.value != "false") << lines[i];
      if (!m[3].str().empty()) {
        EXPECT_TRUE(std::regex_match(d.unit, unit)) << "unit not in Modelica syntax: " << d.unit;
      }
    }
    record.declarations.push_back(d);
  }
  return record;
}

const ModelicaDeclaration* find_declaration(const ModelicaRecord& r, const std::string& name) {
  for (const auto& d : r.declarations) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

TEST(ModelicaExport, RecordIsStructurallyValidWithExactValuesAndModelicaUnits) {
  const ParameterSet set = example_set();
  const std::string text = export_modelica(set);
  const ModelicaRecord record = parse_modelica(text);
  EXPECT_EQ(record.name, "BoomParameters");
  EXPECT_EQ(record.declarations.size(), set.parameters.size() + set.effects.size());

  EXPECT_THAT(text, HasSubstr("  parameter Real valve_natural_frequency(unit=\"rad/s\") = 40.5 "
                              "\"valve.natural_frequency: natural frequency of the spool response; fitted, "
                              "standard error 0.3 rad/s\";\n"));
  EXPECT_THAT(text, HasSubstr("  parameter Boolean coulomb_friction = true \"effect coulomb_friction\";\n"));

  struct Expected {
    const char* name;
    const char* unit;
    double value;
  };
  const Expected expected[] = {
      {"valve_natural_frequency", "rad/s", 40.5},
      {"valve_damping_ratio", "1", 0.989},
      {"friction_coulomb_force", "N", 6.0e3 / 7.0},
      {"friction_viscous_coefficient", "N.s/m", 2.0e4},
      {"hose_flow_volume", "m3/s", 1.0e-4 / 3.0},
      {"valve_flow_coefficient", "", 1.234e-7},  // Pa^0.5: no unit modifier, unit in the text
      {"payload_mass", "kg", 350.0},
  };
  for (const auto& e : expected) {
    const ModelicaDeclaration* d = find_declaration(record, e.name);
    ASSERT_NE(d, nullptr) << e.name;
    EXPECT_EQ(d->type, "Real");
    EXPECT_EQ(d->unit, e.unit) << e.name;
    EXPECT_TRUE(bit_equal(std::strtod(d->value.c_str(), nullptr), e.value)) << e.name << " written as " << d->value;
  }
  EXPECT_EQ(find_declaration(record, "hose_flow_volume")->value, "3.3333333333333335e-05");  // shortest exact
  EXPECT_THAT(find_declaration(record, "valve_flow_coefficient")->description, HasSubstr("[unit m^3/(s Pa^0.5)]"));
  EXPECT_THAT(find_declaration(record, "payload_mass")->description, HasSubstr("\\\"as weighed\\\""));
  EXPECT_EQ(find_declaration(record, "transport_delay")->value, "false");
}

TEST(ModelicaExport, SanitisesIdentifiersAndRecordName) {
  EXPECT_EQ(modelica_record_name("boom"), "BoomParameters");
  EXPECT_EQ(modelica_record_name("excavator-arm"), "ExcavatorArmParameters");
  EXPECT_EQ(modelica_record_name("2dof"), "P2dofParameters");
  EXPECT_EQ(modelica_identifier("model"), "model_");
  EXPECT_EQ(modelica_identifier("_private"), "p_private");
  EXPECT_EQ(modelica_identifier("2nd-stage_flow gain"), "p2nd_stage_flow_gain");

  const ParameterSet set = awkward_set();
  const ModelicaRecord record = parse_modelica(export_modelica(set));  // all lines valid, names unique
  EXPECT_EQ(record.name, "ExcavatorArmParameters");
  EXPECT_EQ(record.declarations.size(), set.parameters.size() + set.effects.size());
  for (const char* name : {"p2nd_stage_flow_gain", "valve_end", "valve_a_b", "valve_a_b_2", "cylinder_piston_area",
                           "ventil_d_mpfung", "model_", "p_private", "end_stop_damping"}) {
    EXPECT_NE(find_declaration(record, name), nullptr) << name;
  }
}

TEST(ExportFormat, ParsesTheThreeNamesAndRejectsOthers) {
  EXPECT_EQ(parse_export_format("json"), ExportFormat::kJson);
  EXPECT_EQ(parse_export_format("matlab"), ExportFormat::kMatlab);
  EXPECT_EQ(parse_export_format("modelica"), ExportFormat::kModelica);
  try {
    parse_export_format("fmu");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown export format 'fmu' (choose json, matlab or modelica)"));
  }
  const ParameterSet set = example_set();
  EXPECT_EQ(export_parameter_set(set, ExportFormat::kJson), parameter_set_text(set));
}

// --- command line ---------------------------------------------------------------------------------

struct CommandRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

CommandRun run_hydroid(const std::string& arguments, const TempDir& dir) {
  const std::string out_file = dir.file("stdout.txt");
  const std::string err_file = dir.file("stderr.txt");
  const std::string command =
      std::string("'") + HYDROID_BINARY + "' " + arguments + " > '" + out_file + "' 2> '" + err_file + "'";
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_text(out_file);
  run.err = read_text(err_file);
  return run;
}

TEST(ExportCommand, WritesEachFormatToStdoutOrFile) {
  TempDir dir;
  const std::string params = dir.file("boom.json");
  write_parameter_set(sketch_set(), params, false);
  const ParameterSet read_back = read_parameter_set(params);

  const CommandRun matlab = run_hydroid("export '" + params + "' --format matlab", dir);
  ASSERT_EQ(matlab.exit_code, 0) << matlab.err;
  EXPECT_EQ(matlab.out, export_matlab(read_back));

  const CommandRun json = run_hydroid("export '" + params + "' --format json", dir);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(json.out, read_text(params));  // the file was already normalised

  const std::string mo = dir.file("BoomParameters.mo");
  const CommandRun modelica = run_hydroid("export '" + params + "' --format modelica -o '" + mo + "'", dir);
  ASSERT_EQ(modelica.exit_code, 0) << modelica.err;
  EXPECT_EQ(modelica.out, "");
  EXPECT_EQ(read_text(mo), export_modelica(read_back));
}

TEST(ExportCommand, ExistingOutputNeedsForce) {
  TempDir dir;
  const std::string params = dir.file("boom.json");
  write_parameter_set(sketch_set(), params, false);
  const std::string out = dir.file("boom.m");
  write_text(out, "% my own edits\n");

  const CommandRun refused = run_hydroid("export '" + params + "' --format matlab -o '" + out + "'", dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr(out + ": output file exists; not overwritten (use --force to replace it)"));
  EXPECT_EQ(read_text(out), "% my own edits\n");

  const CommandRun forced = run_hydroid("export '" + params + "' --format matlab -o '" + out + "' --force", dir);
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(read_text(out), export_matlab(read_parameter_set(params)));
}

TEST(ExportCommand, BadParameterFileExits2NamingFileLineColumn) {
  TempDir dir;
  const std::string params = dir.file("boom.json");
  write_text(params, "{\n  \"hydroid_parameter_file\": 1,\n  \"model\": \"boom\",\n  \"parameters\": {\n"
                     "    \"friction.coulomb_force\": {\"value\": \"6000\", \"unit\": \"N\"}}}\n");
  const std::string out = dir.file("boom.mo");
  const CommandRun bad = run_hydroid("export '" + params + "' --format modelica -o '" + out + "'", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr(params + ":5:41: parameter 'friction.coulomb_force': expected a number for "
                                          "\"value\", found string"));
  EXPECT_FALSE(fs::exists(out));

  write_text(params, "{\"hydroid_parameter_file\": 1,\n\"model\": \"boom\" \"parameters\": {}}");
  const CommandRun syntax = run_hydroid("export '" + params + "' --format json", dir);
  EXPECT_EQ(syntax.exit_code, 2);
  EXPECT_THAT(syntax.err, HasSubstr(params + ":2:17: parameter file is not valid JSON: syntax error while parsing "
                                              "object - unexpected string literal"));

  const CommandRun missing = run_hydroid("export '" + dir.file("absent.json") + "' --format json", dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("absent.json: cannot open parameter file: No such file or directory"));
}

TEST(ExportCommand, UnknownFormatIsAUsageError) {
  TempDir dir;
  const std::string params = dir.file("boom.json");
  write_parameter_set(example_set(), params, false);
  const CommandRun run = run_hydroid("export '" + params + "' --format fmu", dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("fmu"));
}

}  // namespace
}  // namespace hydroid
