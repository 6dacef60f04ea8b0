// hydroid: identify the parameters of hydraulic systems from recorded experiments.
// Exit codes: 0 ok, 1 usage error, 2 bad input, 3 a fit or simulation that failed.
//
// Ceres logs through glog. It is initialised once here, logs only to stderr (never files in /tmp),
// and only with --verbose (any position; a subcommand's own --verbose counts too): what Ceres
// reports that matters to a user (a rank-deficient covariance, an iteration limit) becomes hydroid's
// own warning in the fit summaries.

#include <glog/logging.h>

#include <iostream>
#include <memory>

#include "command_registry.h"
#include "ident/core/input_error.h"
#include "ident/core/run_failure.h"

namespace {

/// glog for Ceres: stderr only, silent below FATAL unless `verbose`.
void configure_logging(const char* program, bool verbose) {
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = verbose ? google::GLOG_INFO : google::GLOG_FATAL;
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging(program);
}

/// --verbose given to the program or to the chosen subcommand.
bool verbose_requested(const CLI::App& app) {
  if (app.count("--verbose") > 0) return true;
  for (const CLI::App* sub : app.get_subcommands()) {
    const CLI::Option* own = sub->get_option_no_throw("--verbose");
    if (own != nullptr && own->count() > 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  configure_logging(argv[0], false);
  CLI::App app{"hydroid: identify the parameters of hydraulic systems from recorded experiments"};
  app.set_version_flag("--version", std::string("hydroid ") + HYDROID_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // a subcommand's unknown option is tried here: `hydroid fit CONFIG --verbose`
  app.add_flag("--verbose", "show the solver library's (Ceres') own log lines on stderr");

  std::function<int()> action;
  for (const auto& command : hydroid::registered_commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    auto run = std::make_shared<std::function<int()>>(command.setup(*sub));
    sub->callback([run, &action] { action = *run; });
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  }
  configure_logging(argv[0], verbose_requested(app));

  try {
    return action ? action() : 1;
  } catch (const hydroid::InputError& e) {
    std::cerr << "hydroid: error: " << e.what() << "\n";
    return 2;
  } catch (const hydroid::RunFailure& e) {
    std::cerr << "hydroid: failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "hydroid: internal error: " << e.what() << "\n";
    return 3;
  }
}
