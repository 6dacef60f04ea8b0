// The bad-input table of issue 16: one row per class of input that crashed, hung, wrote a
// non-finite result, was accepted although invalid, or was refused without saying where. Each row
// runs the built hydroid on files made here and asserts the exit code and the located message
// (a regex searched in stdout + stderr); some rows also assert what must not appear.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using test_support::run_hydroid;

const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("hydroid_bad_input_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string source(const std::string& relative) { return std::string(HYDROID_SOURCE_DIR) + "/" + relative; }

void write(const std::string& name, const std::string& text) {
  std::ofstream(dir() / name, std::ios::binary) << text;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first `rows` data rows of a bundled actuator record, with `edit(row, fields)` applied.
void write_actuator_record(const std::string& name, std::size_t rows,
                           const std::function<void(std::size_t, std::vector<std::string>&)>& edit) {
  std::istringstream in(read(source("datasets/table_sine_10mm.csv")));
  std::string line, out;
  std::size_t row = 0;
  while (std::getline(in, line) && row < rows) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == 't') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    edit(row++, fields);
    for (std::size_t j = 0; j < fields.size(); ++j) out += (j ? "," : "") + fields[j];
    out += "\n";
  }
  write(name + ".csv", out);
  write(name + ".json", read(source("datasets/table_sine_10mm.json")));
}

/// A whole-system fit of the actuator's viscous friction on `csv` (validated on it too).
std::string actuator_config(const std::string& csv) {
  return R"({"model": "system", "options": {"system": "actuator", "effects": ["viscous_friction"]},
 "start": ")" + source("datasets/nominal/actuator.json") + R"(",
 "experiments": [")" + csv + R"("], "validation": [")" + csv + R"("],
 "free": {"friction.viscous_coefficient": {"start": 2000, "lower": 0, "upper": 1e6}},
 "signals": {"y": {}}})";
}

/// A valve_bench generate spec with `sensors` and `simulation` members spliced in.
std::string valve_spec(const std::string& u, const std::string& extra) {
  return R"({"name": "g", "system": "valve_bench", "duration": 1.0, "sample_rate": 100, "seed": 1,
 "inputs": {"u": )" + u + R"(, "pS": {"type": "constant", "value": 1e7},
            "pT": {"type": "constant", "value": 1e5}, "pA": {"type": "constant", "value": 5e6},
            "pB": {"type": "constant", "value": 5e6}},
 "outputs": ["x"])" + extra + "}";
}

void make_files() {
  static bool made = false;
  if (made) return;
  made = true;
  const std::string small = "t,u,pS\n0,0,100\n0.01,0.1,100\n0.02,0.2,100\n0.03,0.3,100\n";
  write("small.csv", small);
  write("small.json", R"({"units": {"pS": "bar"}})");
  write("huge_bar.csv", "t,u,pS\n0,0,100\n0.01,0.1,1e308\n0.02,0.2,100\n");
  write("huge_bar.json", R"({"units": {"pS": "bar"}})");
  write("huge_pa.csv", "t,pS\n0,1e308\n0.01,-1.7e308\n0.02,1.7e308\n");
  // Endless and special files.
  fs::create_symlink("/dev/zero", dir() / "zero.csv");
  write("piped.csv", small);
  ::mkfifo((dir() / "piped.json").c_str(), 0600);
  fs::create_directories(dir() / "folder.json");
  fs::create_directories(dir() / "runs");
  // Parameter files.
  write("boom_bar.json", R"({"hydroid_parameter_file": 1, "model": "boom", "parameters": {
  "valve.natural_frequency": {"value": 40.5, "unit": "bar"}}})");
  write("valve_ms.json", R"({"hydroid_parameter_file": 1, "model": "valve_dynamics", "parameters": {
  "valve.delay": {"value": 28, "unit": "ms"}}})");
  write("boom_typo.json", R"({"hydroid_parameter_file": 1, "model": "boom", "parameters": {
  "valve.natural_frequncy": {"value": 40.5, "unit": "rad/s"}}})");
  write("nul_key.json", R"({"hydroid_parameter_file": 1, "model": "boom", "parameters": {
  "valve.a\u0000b": {"value": 1, "unit": "-"}}})");
  // Records for the whole-system fit: a 1000 s gap, a 1e308 position sample.
  write_actuator_record("gap", 400, [](std::size_t row, std::vector<std::string>& f) {
    if (row >= 200) f[0] = std::to_string(std::stod(f[0]) + 1000.0);
  });
  write_actuator_record("huge", 400, [](std::size_t row, std::vector<std::string>& f) {
    if (row == 2) f[2] = "1e308";  // y [m]
  });
  write("fit_gap.json", actuator_config("gap.csv"));
  write("fit_huge.json", actuator_config("huge.csv"));
  // Fit configurations with a bad "columns" entry, a directory as experiment, a CSV as start.
  write("fit_columns.json", R"({"model": "friction_force_balance",
 "experiments": [{"path": "small.csv",
                  "columns": {"nope": "F"}}],
 "free": {"friction.viscous_coefficient": {}}})");
  write("fit_folder.json", R"({"model": "friction_force_balance",
 "experiments": ["runs"], "free": {"friction.viscous_coefficient": {}}})");
  write("fit_start_csv.json", R"({"model": "friction_force_balance", "experiments": ["small.csv"],
 "start": "small.csv", "free": {"friction.viscous_coefficient": {}}})");
  // The valve stage with a known value it does not read.
  std::string valve = read(source("fits/frf_valve_servovalve.json"));
  valve.replace(valve.find("\"../datasets/"), 13, "\"" + source("datasets/"));
  write("frf_valve.json", valve);
  valve.replace(valve.rfind('}'), 1, ", \"fixed\": {\"valve.delay\": 0}}");
  write("frf_valve_fixed.json", valve);
  // Generate specs.
  const std::string constant_u = R"({"type": "constant", "value": 0.1})";
  write("gen_step.json", valve_spec(constant_u, R"(, "simulation": {"integrator": "rk4", "step": 1e-12})"));
  write("gen_noise.json", valve_spec(constant_u, R"(, "sensors": {"x": {"noise": 1e308}})"));
  write("gen_period.json",
        valve_spec(R"({"type": "multisine", "amplitude": 0.1, "f_min": 1, "f_max": 10, "period": 0})", ""));
  write("gen_rate.json", valve_spec(constant_u, R"(, "sensors": {"x": {"noise": 0.001, "sample_rate": 0}})"));
}

struct Row {
  std::string name;
  std::string args;         ///< {D} = the test folder
  int code;                 ///< expected exit code
  std::string message;      ///< regex that must be found in the output
  std::string absent = "";  ///< regex that must not be found ("" = none)
  std::string environment = "";  ///< "NAME=value" for this run
};

std::string expand(std::string text) {
  for (std::size_t at; (at = text.find("{D}")) != std::string::npos;) text.replace(at, 3, dir().string());
  return text;
}

class BadInput : public ::testing::TestWithParam<Row> {};

TEST_P(BadInput, ExitCodeAndLocatedMessage) {
  make_files();
  const Row& row = GetParam();
  const test_support::CommandRun run = run_hydroid(expand(row.args), row.environment);
  EXPECT_EQ(run.code, row.code) << run.output;
  EXPECT_TRUE(std::regex_search(run.output, std::regex(expand(row.message)))) << "expected /" << row.message
                                                                               << "/ in:\n" << run.output;
  if (!row.absent.empty()) {
    EXPECT_FALSE(std::regex_search(run.output, std::regex(row.absent))) << "unexpected /" << row.absent
                                                                        << "/ in:\n" << run.output;
  }
  EXPECT_EQ(run.output.find("internal error"), std::string::npos) << run.output;
}

const Row kRows[] = {
    // 1. Endless or special files: refused before they are read, naming the path.
    {"link_to_dev_zero", "inspect {D}/zero.csv", 2,
     R"({D}/zero\.csv: is not a regular file \(a character device\); expected a data file)"},
    {"fifo_sidecar", "inspect {D}/piped.csv", 2,
     R"({D}/piped\.json: is not a regular file \(a FIFO \(named pipe\)\); expected a sidecar)"},
    {"directory_parameter_file", "export {D}/folder.json --format json", 2,
     R"({D}/folder\.json: is a directory; expected a parameter file)"},
    {"file_above_the_cap", "inspect {D}/small.csv", 2,
     R"({D}/small\.csv: is \d+ bytes, larger than the 16 bytes limit for a data file; set the environment )"
     R"(variable HYDROID_MAX_DATA_FILE_SIZE)",
     "", "HYDROID_MAX_DATA_FILE_SIZE=16"},
    // 2. Unbounded work: counted and refused before it starts.
    {"generate_tiny_step", "generate {D}/gen_step.json -o {D}/runs --force", 2,
     R"(gen_step\.json:5:\d+: generate spec: duration / step = 1 s / 1e-12 s needs 1e\+12 integration points, )"
     R"(more than the limit of 5e\+07; check the spec, or raise the limit with --max-points)"},
    {"fit_through_a_time_gap", "fit {D}/fit_gap.json -o {D}/gap.params.json --force", 2,
     R"(gap\.csv:202:1: time gap: t jumps from 0\.0995 s to 1000\.1 s between samples 200 and 201, a step of )"
     R"(1000\.0005 s = 2000001 times the median step 0\.0005 s \(limit 100\); a whole-system fit)"},
    // 3. Nothing non-finite written or printed.
    {"generate_noise_overflow", "generate {D}/gen_noise.json -o {D}/runs --force", 2,
     R"(gen_noise\.json:5:\d+: generate spec: sensor 'x' \(noise 1e\+308, offset 0, quantisation 0\): sample \d+ )"
     R"(\(t = [\d.e+-]+ s\) of 'x' would be -?inf)"},
    {"inspect_unit_overflow", "inspect {D}/huge_bar.csv", 2,
     R"(huge_bar\.csv:3:3: value 1e\+308 bar in column 'pS' is beyond the range of a double in Pa)", "nan|inf"},
    {"inspect_near_double_max", "inspect {D}/huge_pa.csv", 0, R"(pS +pS +Pa +-1\.7e\+308 +1\.7e\+308 )",
     "nan|inf"},
    // 4. Invalid input accepted: export validates as simulate does; generate refuses zeros.
    {"export_non_si_unit", "export {D}/boom_bar.json --format matlab", 2,
     R"(boom_bar\.json:2:3: parameter 'valve\.natural_frequency': unit "bar", but model 'boom' expects "rad/s")"},
    {"export_non_si_unit_of_a_fit_model", "export {D}/valve_ms.json --format json", 2,
     R"(valve_ms\.json:2:3: parameter 'valve\.delay': unit "ms" is not SI \(1 ms = 0\.001 s\))"},
    {"export_misspelt_name", "export {D}/boom_typo.json --format modelica", 2,
     R"(boom_typo\.json:2:3: unknown parameter 'valve\.natural_frequncy' for model 'boom' \(nearest known )"
     R"(name: 'valve\.natural_frequency'\))"},
    {"generate_period_zero", "generate {D}/gen_period.json -o {D}/runs --force", 2,
     R"(gen_period\.json:2:\d+: input 'u' \(multisine\): period must be > 0 s, found 0 \(leave it out for the )"
     R"(experiment's duration\) \(at /inputs/u/period\))"},
    {"generate_sensor_rate_zero", "generate {D}/gen_rate.json -o {D}/runs --force", 2,
     R"(gen_rate\.json:5:\d+: sensor 'x': sample_rate must be > 0 Hz, found 0 \(leave it out for the dataset's )"
     R"(rate\) \(at /sensors/x/sample_rate\))"},
    {"valve_stage_ignores_fixed", "fit {D}/frf_valve_fixed.json -o {D}/valve.params.json --force", 2,
     R"(frf_valve_fixed\.json:\d+:\d+: at /fixed/valve\.delay: "valve\.delay" is fixed, but the valve stage does )"
     R"(not read it \(its known values: none\))"},
    // 5. Messages that name where.
    {"configuration_columns_key", "fit {D}/fit_columns.json -o {D}/c.params.json --force", 2,
     R"(fit_columns\.json:3:31: fit configuration "columns" "nope": "F": key 'nope' names no column of )"
     R"([^;]*small\.csv; its columns are: t, u, pS)",
     "--map"},
    {"experiment_is_a_directory", "fit {D}/fit_folder.json -o {D}/f.params.json --force", 2,
     R"(runs: is a directory; expected a data file \(the data file, named by "/experiments/0" at )"
     R"([^)]*fit_folder\.json:2:18\))"},
    {"start_names_a_csv", "fit {D}/fit_start_csv.json -o {D}/s.params.json --force", 2,
     R"(small\.csv:1:2: parameter file is not valid JSON.*\(a start parameter file, named by "/start" at )"
     R"([^)]*fit_start_csv\.json:2:11\))"},
    {"nul_in_a_key", "export {D}/nul_key.json --format json", 2,
     R"(nul_key\.json:2:3: unknown parameter 'valve\.a\\u0000b' for model 'boom' \(no known name is close)"},
    {"baseline_on_a_1e308_sample", "diagnose {D}/fit_huge.json -o {D}/d.params.json --force", 2,
     R"(huge\.csv: signal 'y' sample 3 \(from 1, t = 0\.001 s\) is 1e\+308 m, more than 1e\+150 times its )"
     R"(sigma 5\.008e-06 m: its squared residual would overflow the fit's cost)",
     "max_num_consecutive_invalid_steps|InitGoogleLogging|inf|nan"},
    // 6. Late failure: the output folder is checked before the data are read.
    {"output_folder_missing", "fit {D}/fit_columns.json -o {D}/no_such_folder/out.json", 2,
     R"(no_such_folder/out\.json: cannot write: directory '[^']*no_such_folder' does not exist)", "names no column"},
    // 7. glog/Ceres noise: silent without --verbose; rank deficiency as hydroid's own warning.
    {"ceres_log_lines_hidden", "fit {D}/frf_valve.json -o {D}/valve.params.json --force", 0,
     R"(real_pole_pair .*\(1 sigma: rank-deficient\)\n +the covariance is rank deficient at this estimate: )"
     R"(rank-deficient Jacobian \(singular value ratio [\d.e+-]+\): the data cannot separate the direction )"
     R"([+-]0\.\d\d\*valve\.pole_1 [+-]0\.\d\d\*valve\.pole_2)",
     "InitGoogleLogging|covariance_impl\\.cc"},
    {"ceres_log_lines_with_verbose", "fit {D}/frf_valve.json -o {D}/valve.params.json --force --verbose", 0,
     R"(covariance_impl\.cc)", "InitGoogleLogging"},
};

INSTANTIATE_TEST_SUITE_P(Issue16, BadInput, ::testing::ValuesIn(kRows),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });

}  // namespace
}  // namespace hydroid
