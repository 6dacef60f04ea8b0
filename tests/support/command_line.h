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

/// `hydroid ARGS` (ARGS as typed on a shell command line), with `environment` ("NAME=value ...")
/// set for that run only.
inline CommandRun run_hydroid(const std::string& args, const std::string& environment = "") {
  const std::string command =
      (environment.empty() ? "" : environment + " ") + std::string(HYDROID_BINARY) + " " + args + " 2>&1";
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
