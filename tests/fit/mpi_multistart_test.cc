// `mpirun -n 2` and `-n 3 hydroid fit` of the bundled friction example (fits/friction_example.json:
// a multistart of 8 Latin-hypercube starts plus the given one) against the single-process fit: the
// starts are solved on different ranks, and the parameter file is the single-process one to the
// last digit (but "created"), the global stage's start and evaluation counts included. Skipped in
// a build without MPI.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(MpiMultistart, RanksWriteTheSameParameterFileAsOneProcess) {
#ifndef HYDROID_WITH_MPI
  GTEST_SKIP() << "hydroid built without MPI (HYDROID_WITH_MPI off)";
#else
  const fs::path dir = fs::temp_directory_path() / ("hydroid_mpi_multistart_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string config = std::string(HYDROID_SOURCE_DIR) + "/fits/friction_example.json";
  const auto serial = test_support::run_hydroid("fit " + config + " -o " + (dir / "serial.params.json").string());
  ASSERT_EQ(serial.code, 0) << serial.output;
  const nlohmann::ordered_json reference = batch_test::without_timings(dir / "serial.params.json");
  ASSERT_EQ(reference["fit_quality"]["global_stage"]["method"], "multistart") << reference.dump(2);
  ASSERT_EQ(reference["fit_quality"]["global_stage"]["starts"], 9);

  for (int ranks : {2, 3}) {
    const fs::path output = dir / ("ranks" + std::to_string(ranks) + ".params.json");
    const auto distributed = test_support::run_hydroid_on_ranks(MPIEXEC, ranks, "fit " + config + " -o " + output.string());
    ASSERT_EQ(distributed.code, 0) << distributed.output;
    EXPECT_EQ(batch_test::without_timings(output).dump(2), reference.dump(2)) << ranks << " ranks";
    // Rank 0 alone prints the summary.
    const std::string& out = distributed.output;
    EXPECT_THAT(out, HasSubstr("global stage: multistart, 9 start(s)"));
    EXPECT_EQ(out.find("global stage: multistart"), out.rfind("global stage: multistart")) << out;
  }
  fs::remove_all(dir);
#endif
}

}  // namespace
}  // namespace hydroid
