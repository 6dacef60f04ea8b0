// FRF CSV files: write/read round trip, analyser-style files (mag/phase, other column names),
// and errors naming file, line and column.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "ident/core/input_error.h"
#include "ident/frequency/frf_io.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("hydroid_frf_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string error_of(const std::string& text) {
  try {
    frequency::parse_frf_csv(text, "meas.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FrfIo, RoundTripKeepsTwelveSignificantDigits) {
  frequency::Frf f;
  for (int k = 1; k <= 50; ++k) {
    const double fr = 0.5 * k;
    // A response whose phase passes -180 deg, to exercise unwrapping.
    f.frequency.push_back(fr);
    f.response.push_back(std::polar(1.0 / (1.0 + 0.01 * fr * fr), -0.2 * fr));
    f.coherence.push_back(0.9 + 0.001 * k);
    f.relative_sigma.push_back(0.01 / k);
  }
  const std::string path = temp_path("roundtrip.csv");
  std::filesystem::remove(path);
  frequency::write_frf_csv(path, f, "test", false);
  EXPECT_THROW(frequency::write_frf_csv(path, f, "test", false), InputError);  // exists, no --force
  const frequency::Frf r = frequency::read_frf_csv(path);
  ASSERT_EQ(r.size(), f.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    // %.12g output: 12 significant digits, relative rounding <= 5e-12 per value.
    EXPECT_NEAR(r.frequency[k], f.frequency[k], 5e-12 * f.frequency[k]);
    EXPECT_NEAR(std::abs(r.response[k] - f.response[k]), 0.0, 1e-11 * std::abs(f.response[k]));
    EXPECT_NEAR(r.coherence[k], f.coherence[k], 5e-12);
    EXPECT_NEAR(r.relative_sigma[k], f.relative_sigma[k], 5e-12 * f.relative_sigma[k]);
  }
  // Unwrapped phase: the last line is at -0.2*25 rad = -286.5 deg, not wrapped to +73.5.
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) last = line;
  const double phase = std::stod(last.substr(last.find(',', last.find(',') + 1) + 1));
  EXPECT_NEAR(phase, -0.2 * 25.0 * 180.0 / M_PI, 1e-8);
}

TEST(FrfIo, ReadsAnalyserMagnitudePhaseFiles) {
  const frequency::Frf r = frequency::parse_frf_csv(
      "# exported by an analyser\nFrequency, Mag_dB, Phase_deg, Coh\n1, 0, -90, 0.99\n2, -6.0205999133, 180, 1\n",
      "an.csv");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r.response[0].real(), 0.0, 1e-15);
  EXPECT_NEAR(r.response[0].imag(), -1.0, 1e-15);
  EXPECT_NEAR(r.response[1].real(), -0.5, 1e-10);
  EXPECT_NEAR(r.coherence[1], 1.0, 0.0);
  EXPECT_TRUE(r.relative_sigma.empty());
}

TEST(FrfIo, ErrorsNameFileLineAndColumn) {
  EXPECT_THAT(error_of("f_Hz,re,im\n1,0.5,abc\n"), HasSubstr("meas.csv:2:7: expected a finite number for the imaginary part, found 'abc'"));
  EXPECT_THAT(error_of("f_Hz,re\n1,0.5\n"), HasSubstr("meas.csv:1:1: FRF header needs the response as columns re and im"));
  EXPECT_THAT(error_of("re,im\n1,0.5\n"), HasSubstr("meas.csv:1:1: FRF header has no frequency column"));
  EXPECT_THAT(error_of("f,re,im\n1,0.5,0\n1,0.4,0\n"), HasSubstr("meas.csv:3:1: frequencies must be strictly increasing"));
  EXPECT_THAT(error_of("f,re,im\n0,0.5,0\n"), HasSubstr("meas.csv:2:1: frequency must be > 0 Hz"));
  EXPECT_THAT(error_of("f,re,im,coherence\n1,0.5,0,1.5\n"), HasSubstr("meas.csv:2:9: coherence must be in [0, 1]"));
  EXPECT_THAT(error_of("f,re,im\n1,0.5\n"), HasSubstr("meas.csv:2:3: expected 3 comma-separated fields as in the header, found 2"));
  EXPECT_THAT(error_of("f,re,re\n"), HasSubstr("meas.csv:1:6: duplicate column 're'"));
  EXPECT_THAT(error_of("# only a comment\n"), HasSubstr("FRF file has no header line"));
  EXPECT_THAT(error_of("f,re,im\n"), HasSubstr("has a header but no data lines"));
  try {
    frequency::read_frf_csv("/nonexistent/dir/x.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/x.csv: cannot open"));
  }
}

}  // namespace
}  // namespace hydroid
