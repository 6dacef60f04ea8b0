#pragma once
// Subcommands register themselves here from their own file in apps/commands/, so adding a command
// touches no shared file:
//
//   static const bool registered = hydroid::register_command({"inspect", "Summarise a dataset", setup});
//
// `setup` adds options to the CLI11 subcommand and returns the action to run when it is chosen.
// The action returns the process exit code (0 ok); it may throw hydroid::InputError (exit 2) or
// hydroid::RunFailure (exit 3); CLI11 usage errors exit 1.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace hydroid {

struct Command {
  std::string name;
  std::string summary;
  std::function<std::function<int()>(CLI::App&)> setup;
};

bool register_command(Command command);
const std::vector<Command>& registered_commands();

}  // namespace hydroid
