// `mpirun -n 3 hydroid batch` when things go wrong, against the single-process run of the same
// manifest (6 items of 6 s actuator records, ~0.5 s of fitting each, so a rank killed after the
// first result is in the middle of an item; and one bad record):
//  - rank 1 SIGKILLed mid-batch (mpirun --enable-recovery keeps the others): rank 0 gives it up after
//    --rank-timeout 2 s of silence, retries its item on rank 2, says so in the progress, on stdout and
//    in the summary's note; every item file is the single-process one (but the run's timings) and
//    summary.csv is the single-process one but that note;
//  - the job terminated mid-batch (mpirun and its ranks), then the same command again: the items finished before the
//    interruption are skipped, the rest run, and summary.csv is the single-process one with those
//    items "skipped" instead of "done".
// Skipped in a build without MPI.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

extern char** environ;

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using namespace batch_test;
using ::testing::HasSubstr;

#ifdef HYDROID_WITH_MPI
const std::vector<std::string> kGoodItems = {"r_1", "r_2", "r_3", "r_4", "r_5", "r_6"};

/// The generated records, 6 s long (a fifth would do for the fit, but an item must last long enough
/// to be killed in, ~0.5 s), and the single-process run's results in serial/.
class MpiFault : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hydroid_mpi_fault_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    // rk4: 0.1 s a record instead of 2 s; how well the data match the model does not matter here.
    ASSERT_EQ(write_campaign(dir_, 6, {{"duration", 6.0}, {"simulation", {{"integrator", "rk4"}}}}), "");
    const auto serial = test_support::run_hydroid("batch " + manifest("serial") + " --quiet --gnuplot ''");
    ASSERT_EQ(serial.code, 2) << serial.output;  // the bad record
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string manifest(const std::string& output) { return write_campaign_manifest(dir_, output); }

  /// serial/summary.csv with `output`'s folder in its paths.
  static std::string serial_summary(const std::string& output) {
    return std::regex_replace(read(dir_ / "serial" / "summary.csv"), std::regex("/serial/"), "/" + output + "/");
  }

  /// Every good item's file in `output` against the single-process one.
  static void expect_serial_files(const std::string& output) {
    for (const std::string& item : kGoodItems) {
      const std::string file = item + ".params.json";
      ASSERT_TRUE(fs::exists(dir_ / output / file)) << output << ": " << file;
      EXPECT_EQ(without_timings(dir_ / output / file).dump(2), without_timings(dir_ / "serial" / file).dump(2))
          << output << ": " << file;
    }
  }

  static std::set<std::string> finished_items(const std::string& output) {
    std::set<std::string> items;
    for (const std::string& item : kGoodItems)
      if (fs::exists(dir_ / output / (item + ".params.json"))) items.insert(item);
    return items;
  }

  static fs::path dir_;
};
fs::path MpiFault::dir_;

/// A command started in the background (`sh -c "exec COMMAND > LOG 2>&1"`: the pid is COMMAND's).
struct Background {
  pid_t pid = -1;
  fs::path log;
};

Background start(const std::string& command, const fs::path& log) {
  Background b;
  b.log = log;
  const std::string line = "exec " + command + " > '" + log.string() + "' 2>&1";
  char* argv[] = {const_cast<char*>("sh"), const_cast<char*>("-c"), const_cast<char*>(line.c_str()), nullptr};
  if (posix_spawn(&b.pid, "/bin/sh", nullptr, nullptr, argv, environ) != 0) b.pid = -1;
  return b;
}

/// Exit code (-1 when killed by a signal).
int finish(const Background& b) {
  int status = 0;
  waitpid(b.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& path) {
  std::string text = read(path);
  for (char& c : text)
    if (c == '\0') c = '\n';
  return text;
}

/// The hydroid processes whose command line names `manifest`, with MPI rank `rank` (-1: any).
std::vector<pid_t> ranks_of(const std::string& manifest, int rank) {
  std::vector<pid_t> pids;
  std::error_code error;
  for (const fs::directory_entry& e : fs::directory_iterator("/proc", error)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string command = read_text(e.path() / "cmdline");
    const std::string program = command.substr(0, command.find('\n'));
    if (program != HYDROID_BINARY || command.find("\n" + manifest + "\n") == std::string::npos) continue;
    const std::string environment = "\n" + read_text(e.path() / "environ");
    if (environment.find("\nOMPI_COMM_WORLD_RANK=") == std::string::npos) continue;
    if (rank >= 0 && environment.find("\nOMPI_COMM_WORLD_RANK=" + std::to_string(rank) + "\n") == std::string::npos)
      continue;
    pids.push_back(std::stoi(name));
  }
  return pids;
}

void wait_for_results(const fs::path& folder, std::size_t count) {
  for (;;) {
    std::size_t n = 0;
    for (const std::string& item : kGoodItems) n += fs::exists(folder / (item + ".params.json")) ? 1 : 0;
    if (n >= count) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string mpirun(const std::string& options) {
  return std::string(MPIEXEC) + " --oversubscribe --allow-run-as-root " + options + " " + HYDROID_BINARY +
         " batch --gnuplot '' ";
}
#endif

#ifndef HYDROID_WITH_MPI
TEST(MpiFault, NeedsMpi) { GTEST_SKIP() << "hydroid built without MPI (HYDROID_WITH_MPI off)"; }
#else
TEST_F(MpiFault, KilledRankLosesOnlyItsItemWhichIsRetried) {
  const std::string m = manifest("killed");
  const Background job = start(mpirun("--enable-recovery -n 3") + m + " --rank-timeout 2", dir_ / "killed.log");
  ASSERT_GT(job.pid, 0);
  wait_for_results(dir_ / "killed", 1);
  const std::vector<pid_t> rank1 = ranks_of(m, 1);
  ASSERT_EQ(rank1.size(), 1u) << "rank 1 of " << m;
  ::kill(rank1[0], SIGKILL);
  const int code = finish(job);
  const std::string printed = read(dir_ / "killed.log");
  // Open MPI 4.1's mpirun with --enable-recovery exits 0 whatever the ranks return (a later one may
  // pass on rank 0's 2: the bad record); hydroid says so, and summary.json has the batch's code.
  EXPECT_TRUE(code == 0 || code == 2) << code << "\n" << printed;
  if (code == 0) {
    EXPECT_THAT(printed, HasSubstr("hydroid: the batch exits 2, but mpirun --enable-recovery exits 0"));
  }

  // The one item rank 1 held when it died: named in the loss and the retry lines.
  const std::smatch lost = [&] {
    std::smatch match;
    std::regex_search(printed, match,
                      std::regex("batch: rank 1 lost: silent for more than 2 s while running (r_[1-6]), which goes to "
                                 "the next free rank\n"));
    return match;
  }();
  ASSERT_EQ(lost.size(), 2u) << printed;
  const std::string retried = lost[1];
  EXPECT_THAT(printed, HasSubstr("batch: retrying " + retried + " on rank 2\n"));
  EXPECT_THAT(printed, HasSubstr("batch: 7/7 (6 done, 0 skipped, 1 failed), 0 remaining"));
  EXPECT_THAT(printed, HasSubstr("7 items: 6 run, 0 up to date, 1 failed\n"));
  const std::string note = "retried on rank 2: rank 1 stopped responding while running it";
  EXPECT_THAT(printed, HasSubstr("note on " + retried + ": " + note + "\n"));

  expect_serial_files("killed");
  // summary.csv: the single-process one, but the retried item's note (its last cell).
  std::string expected = serial_summary("killed");
  const std::size_t row = expected.find("\n" + retried + ",");
  ASSERT_NE(row, std::string::npos);
  expected.insert(expected.find('\n', row + 1), note);
  EXPECT_EQ(read(dir_ / "killed" / "summary.csv"), expected);
  EXPECT_THAT(read(dir_ / "killed" / "summary" / "index.html"), HasSubstr(note));  // the page's Note column
  const nlohmann::json summary = nlohmann::json::parse(read(dir_ / "killed" / "summary.json"));
  EXPECT_EQ(summary["exit_code"], 2);
  EXPECT_EQ(summary["done"], 6);
  for (const nlohmann::json& r : summary["rows"]) {
    if (r["item"] == retried) {
      EXPECT_EQ(r["note"], note);
    } else {
      EXPECT_FALSE(r.contains("note")) << r.dump();
    }
  }
}

TEST_F(MpiFault, InterruptedJobResumesWithTheSameSummary) {
  const std::string m = manifest("resumed");
  const Background job = start(mpirun("-n 3") + m, dir_ / "interrupted.log");
  ASSERT_GT(job.pid, 0);
  // SIGTERM to mpirun and to every rank at once, as a scheduler cancelling the job does: mpirun
  // alone passes it on about a second later, and items of 0.3-0.4 s on two workers had then all
  // finished on an idle machine (the test found nothing to resume). At most the two items running
  // finish now.
  wait_for_results(dir_ / "resumed", 1);
  for (const pid_t rank : ranks_of(m, -1)) ::kill(rank, SIGTERM);
  ::kill(job.pid, SIGTERM);
  finish(job);
  while (!ranks_of(m, -1).empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::set<std::string> before = finished_items("resumed");
  ASSERT_GE(before.size(), 1u);
  ASSERT_LT(before.size(), kGoodItems.size()) << read(dir_ / "interrupted.log");

  FILE* pipe = popen((mpirun("-n 3") + m + " 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string printed;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) printed.append(buffer, n);
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 2) << printed;  // the bad record
  const std::size_t skipped = before.size(), ran = kGoodItems.size() - before.size();
  EXPECT_THAT(printed, HasSubstr("7 items: " + std::to_string(ran) + " run, " + std::to_string(skipped) +
                                     " up to date, 1 failed\n"));

  expect_serial_files("resumed");
  // summary.csv: the single-process one, with the items finished before the interruption skipped.
  std::string expected = serial_summary("resumed");
  for (const std::string& item : before) {
    const std::string done_row = "\n" + item + ",r," + item.substr(2) + ",,done,";
    const std::size_t at = expected.find(done_row);
    ASSERT_NE(at, std::string::npos) << item;
    expected.replace(at, done_row.size(), "\n" + item + ",r," + item.substr(2) + ",,skipped,");
  }
  EXPECT_EQ(read(dir_ / "resumed" / "summary.csv"), expected);
}
#endif

}  // namespace
}  // namespace hydroid
