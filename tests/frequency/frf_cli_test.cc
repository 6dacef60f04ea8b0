// hydroid frf through the real executable (HYDROID_BINARY): a CSV generated here with a known
// discrete system y[n] = 0.5 u[n] + 0.5 u[n-1], whose FRF is exactly 0.5 (1 + e^{-j w T}), and bad
// inputs that must exit 2 with a message naming the problem.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "ident/frequency/frf_io.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

struct CommandRun {
  int exit_code;
  std::string output;
};

CommandRun run_hydroid(const std::string& arguments) {
  const std::string command = std::string(HYDROID_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  CommandRun result{-1, ""};
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// `hydroid ARGS` exits 2 (bad input) and its message contains `expected`.
void expect_input_error(const std::string& arguments, const std::string& expected) {
  const CommandRun r = run_hydroid(arguments);
  EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
  EXPECT_THAT(r.output, HasSubstr(expected)) << arguments;
}

class FrfCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("hydroid_frf_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    data_ = (dir_ / "fir.csv").string();
    std::ofstream out(data_);
    out << "t,u,y\n";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> d(-0.9, 0.9);
    double previous = 0.0;
    for (int i = 0; i < 16384; ++i) {
      const double u = d(rng);
      char line[96];
      std::snprintf(line, sizeof line, "%.6f,%.17g,%.17g\n", i * 1e-3, u, 0.5 * u + 0.5 * previous);
      out << line;
      previous = u;
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  std::string data_;
};

TEST_F(FrfCommand, WritesFrfCsvWithExpectedColumnsAndValues) {
  const std::string out = (dir_ / "frf.csv").string();
  const CommandRun r = run_hydroid("frf " + data_ + " --in u --out y --segment 1024 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wrote " + out + ": 512 lines"));
  std::ifstream in(out);
  std::string comment, header;
  std::getline(in, comment);
  std::getline(in, header);
  EXPECT_THAT(comment, HasSubstr("# hydroid frf: y over u"));
  EXPECT_THAT(comment, HasSubstr("window hann, segment 1024 samples, 31 segments"));
  EXPECT_EQ(header, "f_Hz,mag_dB,phase_deg,re,im,coherence,rel_sigma");
  const frequency::Frf f = frequency::read_frf_csv(out);
  ASSERT_EQ(f.size(), 512u);
  EXPECT_NEAR(f.frequency[0], 1000.0 / 1024.0, 1e-9);
  // The FIR's memory of one sample leaks across segment edges: error ~ 1/L of the response per
  // segment, averaged down; 0.01 absolute is ~10x that. Noise-free, so coherence ~ 1.
  for (std::size_t k = 0; k < f.size(); k += 50) {
    const double w = 2.0 * M_PI * f.frequency[k] * 1e-3;
    const std::complex<double> truth = 0.5 * (1.0 + std::polar(1.0, -w));
    if (std::abs(truth) < 0.1) continue;  // near the zero at Nyquist the relative error grows
    EXPECT_NEAR(std::abs(f.response[k] - truth), 0.0, 0.01) << f.frequency[k] << " Hz";
    EXPECT_GT(f.coherence[k], 0.99);
  }
  // Existing output without --force: exit 2; with --force: 0.
  EXPECT_EQ(run_hydroid("frf " + data_ + " --in u --out y -o " + out).exit_code, 2);
  EXPECT_EQ(run_hydroid("frf " + data_ + " --in u --out y --force -o " + out).exit_code, 0);
}

TEST_F(FrfCommand, StandardOutputAndPeriodicAndRect) {
  CommandRun r = run_hydroid("frf " + data_ + " --in u --out y --window rect --overlap 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("f_Hz,mag_dB,phase_deg,re,im,coherence,rel_sigma\n"));
  EXPECT_THAT(r.output, HasSubstr("window rect"));
  r = run_hydroid("frf " + data_ + " --in u --out y --periodic 2048");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("periodic, period 2048 samples, 7 periods"));
}

TEST_F(FrfCommand, MapAndUnitRenameAndScaleColumnsAsOtherCommands) {
  // --map u=cmd: the file's column u is the signal cmd; --unit y=mm: y is in mm, so in SI (m) the
  // FRF is 1e-3 of the FIR's 0.5 (1 + e^{-jwT}) (the same tolerance as the unmapped test above).
  const std::string out = (dir_ / "mapped.csv").string();
  CommandRun r = run_hydroid("frf " + data_ + " --in cmd --out y --map u=cmd --unit y=mm --segment 1024 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const frequency::Frf f = frequency::read_frf_csv(out);
  ASSERT_EQ(f.size(), 512u);
  for (std::size_t k = 0; k < f.size(); k += 50) {
    const double w = 2.0 * M_PI * f.frequency[k] * 1e-3;
    const std::complex<double> truth = 0.5e-3 * (1.0 + std::polar(1.0, -w));
    if (std::abs(truth) < 0.1e-3) continue;
    EXPECT_NEAR(std::abs(f.response[k] - truth), 0.0, 0.01e-3) << f.frequency[k] << " Hz";
  }
  // Without the map there is no signal cmd: exit 2 naming it.
  expect_input_error("frf " + data_ + " --in cmd --out y", "cmd");
  // A --map without '=' or an unknown --unit: exit 2 naming the flag or the unit.
  expect_input_error("frf " + data_ + " --in u --out y --map ucmd", "--map");
  expect_input_error("frf " + data_ + " --in u --out y --unit y=furlong", "furlong");
}

TEST_F(FrfCommand, BadInputExitsTwo) {
  CommandRun r = run_hydroid("frf " + data_ + " --in u --out x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("x"));
  EXPECT_THAT(r.output, HasSubstr("fir.csv"));

  // Non-uniform sampling.
  const std::string gappy = (dir_ / "gappy.csv").string();
  {
    std::ofstream out(gappy);
    out << "t,u,y\n";
    for (int i = 0; i < 4096; ++i) out << (i < 2000 ? i * 1e-3 : i * 1e-3 + 0.5) << "," << std::sin(0.1 * i) << "," << std::cos(0.1 * i) << "\n";
  }
  expect_input_error("frf " + gappy + " --in u --out y", "uniform");

  // Record too short for the requested segment.
  expect_input_error("frf " + data_ + " --in u --out y --segment 32768", "exceeds the record");

  // A malformed data file: the loader's file:line:column message.
  const std::string bad = (dir_ / "bad.csv").string();
  {
    std::ofstream out(bad);
    out << "t,u,y\n0,1,2\n0.001,abc,2\n";
  }
  expect_input_error("frf " + bad + " --in u --out y", "bad.csv:3:");

  // Usage error (unknown window): CLI11, exit 1.
  EXPECT_EQ(run_hydroid("frf " + data_ + " --in u --out y --window blackman").exit_code, 1);
}

}  // namespace
}  // namespace hydroid
