#pragma once
// --map COLUMN=NAME and --unit COLUMN=UNIT, repeatable, with the same meaning on every command
// that reads data (fit configurations give the same as "map"/"units" per experiment): the
// LoadOptions of ident/data/experiment.h.

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "ident/data/experiment.h"

namespace hydroid {

struct ColumnFlags {
  std::vector<std::string> maps;   ///< COLUMN=NAME
  std::vector<std::string> units;  ///< COLUMN=UNIT

  /// Registers both options on `app`; `what` names the file, e.g. "file" or "input file".
  void add_to(CLI::App& app, const std::string& what = "file") {
    app.add_option("--map", maps, "map a" + prefix(what) + " column to a signal name, COLUMN=NAME (repeatable)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--unit", units, "unit of a" + prefix(what) + " column, COLUMN=UNIT, e.g. p1=bar (repeatable)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  }

  /// The LoadOptions they give; throws InputError for an argument without '=' or with an empty side.
  LoadOptions load_options() const {
    LoadOptions options;
    for (const auto& m : maps) parse_assignment("--map", m, options.column_map);
    for (const auto& u : units) parse_assignment("--unit", u, options.units);
    return options;
  }

 private:
  static std::string prefix(const std::string& what) {
    const bool vowel = !what.empty() && std::string("aeiou").find(what[0]) != std::string::npos;
    return (vowel ? "n " : " ") + what;
  }
};

}  // namespace hydroid
