#pragma once
// Running the hydroid executable from a test: exit code and everything it printed (stdout and
// stderr together). HYDROID_BINARY is a compile definition of every test (tests/CMakeLists.txt).

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace hydroid::test_support {

struct CommandRun {
  int code = -1;       ///< exit code (-1: did not exit normally)
  std::string output;  ///< stdout + stderr
};

/// A shell command line's exit code and output (stdout and stderr together).
inline CommandRun run_command(const std::string& command_line);

/// `hydroid ARGS` (ARGS as typed on a shell command line), with `environment` ("NAME=value ...")
/// set for that run only.
inline CommandRun run_hydroid(const std::string& args, const std::string& environment = "") {
  return run_command((environment.empty() ? "" : environment + " ") + std::string(HYDROID_BINARY) + " " + args);
}

/// `hydroid ARGS` on `ranks` MPI ranks through the launcher `mpiexec` (oversubscribed: more ranks
/// than cores; allowed as root, as in CI containers).
inline CommandRun run_hydroid_on_ranks(const std::string& mpiexec, int ranks, const std::string& args) {
  return run_command(mpiexec + " --oversubscribe --allow-run-as-root -n " + std::to_string(ranks) + " " +
                     std::string(HYDROID_BINARY) + " " + args);
}

inline CommandRun run_command(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  CommandRun run;
  if (pipe == nullptr) return run;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) run.output.append(buffer, n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace hydroid::test_support
