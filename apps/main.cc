// hydroid: identify the parameters of hydraulic systems from recorded experiments.
// Exit codes: 0 ok, 1 usage error, 2 bad input, 3 a fit or simulation that failed.

#include <iostream>
#include <memory>

#include "command_registry.h"
#include "ident/core/input_error.h"
#include "ident/core/run_failure.h"

int main(int argc, char** argv) {
  CLI::App app{"hydroid: identify the parameters of hydraulic systems from recorded experiments"};
  app.set_version_flag("--version", std::string("hydroid ") + HYDROID_VERSION);
  app.require_subcommand(1);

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
