// The bundled example fit fits/friction_example.json on fits/examples/friction_*.csv (synthetic data
// of tests/fit/friction_data.h; truth Fs = 1200 N, Fc = 800 N, vs = 0.02 m/s, b = 3000 N s/m,
// m = 150 kg, F0 = 400 N; seeds 11 and 23). Regenerate the data:
//   HYDROID_WRITE_EXAMPLE=1 build/tests/fit_fit_examples_test

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "friction_data.h"
#include "ident/data/csv_writer.h"
#include "ident/params/parameter_set.h"

namespace hydroid::fit {
namespace {

namespace fs = std::filesystem;

TEST(FitExamples, FrictionExampleFitsToTheKnownTruth) {
  const fs::path root(HYDROID_SOURCE_DIR);
  if (std::getenv("HYDROID_WRITE_EXAMPLE") != nullptr) {
    const testing::FrictionTruth truth;
    const std::vector<std::string> comments{
        "hydroid fit example: SYNTHETIC friction force-balance data (tests/fit/friction_data.h), NOT a measurement.",
        "Truth: Fs = 1200 N, Fc = 800 N, vs = 0.02 m/s, b = 3000 N s/m, m = 150 kg, F0 = 400 N; A_A = 7.854e-3 m^2, "
        "A_B = 5.027e-3 m^2. Pressure noise 20 kPa, 1 kPa steps."};
    CsvWriteOptions options;
    options.comments = comments;
    options.force = true;
    write_csv((root / "fits/examples/friction_estimation.csv").string(),
              testing::friction_experiment("est", truth, false, 11, 0.12, 0.4, 0.04, 1.7), options);
    write_csv((root / "fits/examples/friction_validation.csv").string(),
              testing::friction_experiment("val", truth, false, 23, 0.08, 0.25, 0.06, 1.1), options);
  }
  const fs::path out = fs::temp_directory_path() / ("hydroid_fit_example_" + std::to_string(::getpid()) + ".json");
  const std::string command = std::string(HYDROID_BINARY) + " fit " + (root / "fits/friction_example.json").string() +
                              " -o " + out.string() + " --force 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  ASSERT_EQ(WEXITSTATUS(pclose(pipe)), 0) << text;
  std::cout << text;
  const ParameterSet set = read_parameter_set(out.string());
  fs::remove(out);
  // Truth within 5 % (the fit's standard errors are 0.7-5.5 %, see FrictionFit tests).
  EXPECT_NEAR(set.value("friction.static_force"), 1200.0, 60.0);
  EXPECT_NEAR(set.value("friction.coulomb_force"), 800.0, 40.0);
  EXPECT_NEAR(set.value("load.force_offset"), 400.0, 20.0);
}

}  // namespace
}  // namespace hydroid::fit
