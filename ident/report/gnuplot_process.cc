#include "ident/report/gnuplot_process.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hydroid::report_detail {
namespace fs = std::filesystem;
namespace {

// Runs `program script` in `directory` with stdout and stderr appended to `log`; returns the exit
// status (-1 if it could not be started or was killed).
int run_gnuplot(const std::string& program, const std::string& directory, const std::string& script,
                const std::string& log) {
  // Everything the child needs is prepared before fork(): between fork() and exec() a child of a
  // multi-threaded process (Ceres, OpenMP) may only make async-signal-safe calls (no allocation).
  // The log is opened here, before the child changes directory (`log` may be relative).
  std::vector<char*> argv{const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()), nullptr};
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t child = ::fork();
  if (child == 0) {
    if (::chdir(directory.c_str()) != 0) ::_exit(126);
    if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);  // dup2 clears close-on-exec on the copies
      ::dup2(log_fd, STDERR_FILENO);
    }
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  if (log_fd >= 0) ::close(log_fd);
  if (null_fd >= 0) ::close(null_fd);
  if (child < 0) return -1;
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tail_of_file(const fs::path& path, std::size_t max_chars) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

std::string find_program(const std::string& name) {
  if (name.empty()) return "";
  // Absolute, because gnuplot is started after changing into the report directory.
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? fs::absolute(name).string() : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    struct stat info {};
    if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(candidate.c_str(), X_OK) == 0) {
      return fs::absolute(candidate).string();
    }
  }
  return "";
}

DrawOutcome draw_plots(std::vector<Plot>& plots, const std::string& program, const std::string& report_dir,
                       const std::string& log) {
  DrawOutcome outcome;
  std::error_code error;
  for (Plot& plot : plots) {
    const int status = run_gnuplot(program, report_dir, "data/" + plot.stem + ".gp", log);
    const fs::path image = fs::path(report_dir) / "img" / (plot.stem + ".png");
    plot.drawn = status == 0 && fs::exists(image) && fs::file_size(image, error) > 0 && !error;
    if (!plot.drawn) {
      ++outcome.failed;
      if (outcome.first_failure.empty())
        outcome.first_failure = plot.stem + " (exit status " + std::to_string(status) + ")";
    }
  }
  if (outcome.failed > 0) outcome.log_tail = tail_of_file(log, 400);
  return outcome;
}

}  // namespace hydroid::report_detail
