// `mpirun -n 2` and `-n 3 hydroid batch` (oversubscribed on a small machine; --allow-run-as-root
// for CI) against the single-process run of the same manifest: rank 0 hands out the items, ranks
// 1.. run them, and every item file is the single-process one to the last digit (but the fields that
// time the run: "created", the system fit's wall_seconds and jacobian_cost_ratio), and summary.csv
// is byte for byte (bad item and all; but the output folder in its paths). Skipped in a build without MPI.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using namespace batch_test;
using ::testing::HasSubstr;

TEST(MpiBatch, RanksWriteTheSameFilesAsOneProcess) {
#ifndef HYDROID_WITH_MPI
  GTEST_SKIP() << "hydroid built without MPI (HYDROID_WITH_MPI off)";
#else
  const fs::path dir = fs::temp_directory_path() / ("hydroid_mpi_batch_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(write_campaign(dir, 4), "");
  auto manifest = [&](const std::string& output) { return write_campaign_manifest(dir, output); };

  const auto serial = test_support::run_hydroid("batch " + manifest("serial") + " --quiet");
  ASSERT_EQ(serial.code, 2) << serial.output;  // the bad record
  const std::vector<std::string> items = {"r_1", "r_2", "r_3", "r_4"};
  for (const std::string& item : items) ASSERT_TRUE(fs::exists(dir / "serial" / (item + ".params.json"))) << item;

  for (int ranks : {2, 3}) {
    const std::string output = "ranks" + std::to_string(ranks);
    const std::string command = std::string(MPIEXEC) + " --oversubscribe --allow-run-as-root -n " +
                                std::to_string(ranks) + " " + HYDROID_BINARY + " batch " + manifest(output) + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string printed;
    char buffer[4096];
    while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) printed.append(buffer, n);
    const int status = pclose(pipe);
    EXPECT_EQ(WEXITSTATUS(status), 2) << printed;
    // Rank 0 alone prints the progress and the summary lines.
    EXPECT_THAT(printed, HasSubstr("batch: 5/5 (4 done, 0 skipped, 1 failed), 0 remaining")) << printed;
    EXPECT_THAT(printed, HasSubstr("5 items: 4 run, 0 up to date, 1 failed"));
    for (const std::string& item : items) {
      const std::string file = item + ".params.json";
      EXPECT_EQ(without_timings(dir / output / file).dump(2), without_timings(dir / "serial" / file).dump(2))
          << ranks << " ranks, " << file;
    }
    // The summary names each item's file, in its own output folder.
    const std::string serial_summary = std::regex_replace(read(dir / "serial" / "summary.csv"),
                                                          std::regex("/serial/"), "/" + output + "/");
    EXPECT_EQ(read(dir / output / "summary.csv"), serial_summary) << ranks << " ranks";
  }
  fs::remove_all(dir);
#endif
}

}  // namespace
}  // namespace hydroid
