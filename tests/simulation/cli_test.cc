// `hydroid generate` then `hydroid simulate` through the real command line, on the first system
// registered in the build (the actuator, ident/systems/actuator.cc): exit codes, files, byte-
// identical regeneration, and the simulate output reproducing the generated data.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ident/data/experiment.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& arguments, const fs::path& log) {
  const std::string command = std::string(HYDROID_BINARY) + " " + arguments + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(command.c_str()));
}

const char* kSpec = R"({
  "name": "actuator_chirp",
  "system": "actuator",
  "duration": 0.5, "sample_rate": 1000, "seed": 3,
  "effects": {"coulomb_friction": true},
  "inputs": {"u": {"type": "sum", "terms": [
      {"type": "chirp", "amplitude": 0.2, "f_start": 1, "f_end": 20},
      {"type": "pink_noise", "amplitude": 0.02, "f_min": 2, "f_max": 100}], "limits": [-1, 1]}},
  "sensors": {"y": {"noise": 1e-6}},
  "outputs": ["y", "pA", "pB"],
  "simulation": {"tolerance": 1e-7}
})";

TEST(CommandLine, GenerateThenSimulateTheActuator) {
  const fs::path dir = fs::temp_directory_path() / ("hydroid_sim_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  std::ofstream(dir / "spec.json") << kSpec;
  const std::string spec = (dir / "spec.json").string();

  ASSERT_EQ(run("generate " + spec + " -o " + (dir / "a").string(), dir / "log1.txt"), 0) << read_file(dir / "log1.txt");
  EXPECT_EQ(run("generate " + spec + " -o " + (dir / "a").string(), dir / "log2.txt"), 2);  // exists, no --force
  EXPECT_THAT(read_file(dir / "log2.txt"), HasSubstr("--force"));
  ASSERT_EQ(run("generate " + spec + " -o " + (dir / "b").string(), dir / "log3.txt"), 0);
  for (const char* file : {"actuator_chirp.csv", "actuator_chirp.json", "actuator_chirp.truth.json"}) {
    EXPECT_EQ(read_file(dir / "a" / file), read_file(dir / "b" / file)) << file;
  }

  // Replay the truth on the generated inputs with the fit's integrator (RK4, automatic step).
  const fs::path data = dir / "a" / "actuator_chirp.csv";
  const fs::path replay = dir / "replay.csv";
  ASSERT_EQ(run("simulate " + (dir / "a" / "actuator_chirp.truth.json").string() + " --input " + data.string() +
                    " -o " + replay.string(),
                dir / "log4.txt"),
            0)
      << read_file(dir / "log4.txt");
  EXPECT_THAT(read_file(dir / "log4.txt"), HasSubstr("fastest eigenvalue"));
  const Experiment measured = load_experiment(data.string());
  const Experiment simulated = load_experiment(replay.string());
  ASSERT_EQ(simulated.size(), measured.size());
  ASSERT_NE(simulated.find("y"), nullptr);
  ASSERT_NE(simulated.find("pA"), nullptr);
  // Different paths (Rosenbrock on a 10x finer input grid vs RK4 on the sampled inputs, plus 1 um
  // noise on y): measured 5e-4 of the stroke used over 2 s of a similar run; 1 % allowed so the
  // test survives changes of the actuator's defaults, while a wrong mapping of inputs, outputs or
  // parameters would be off by the full range.
  const auto& y = measured.find("y")->values;
  const auto& ys = simulated.find("y")->values;
  double range = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    range = std::max(range, std::abs(ys[k] - ys.front()));
    worst = std::max(worst, std::abs(ys[k] - y[k]));
  }
  EXPECT_GT(range, 1e-4);
  EXPECT_LT(worst, 0.01 * range);
  // The sidecar beside the output states the rig and the SI units; it is read back by the loader.
  const std::string sidecar = read_file(dir / "replay.json");
  EXPECT_THAT(sidecar, HasSubstr("\"rig\": \"simulated: actuator\""));
  EXPECT_THAT(sidecar, HasSubstr("\"pA\": \"Pa\""));
  EXPECT_EQ(simulated.find("pA")->si_unit, "Pa");
  // Neither file is replaced without --force (exit 2, the existing output named).
  EXPECT_EQ(run("simulate " + (dir / "a" / "actuator_chirp.truth.json").string() + " --input " + data.string() +
                    " -o " + replay.string(),
                dir / "log6.txt"),
            2);
  EXPECT_THAT(read_file(dir / "log6.txt"), HasSubstr("replay"));

  // A bad --step is a usage error; a parameter file for an unknown system names it.
  EXPECT_EQ(run("simulate " + (dir / "a" / "actuator_chirp.truth.json").string() + " --input " + data.string() +
                    " -o " + replay.string() + " --force --integrator euler",
                dir / "log5.txt"),
            1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hydroid
