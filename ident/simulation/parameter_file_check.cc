#include "ident/simulation/parameter_file_check.h"

#include <fmt/format.h>

#include "ident/core/input_error.h"
#include "ident/data/units.h"
#include "ident/simulation/simulate_experiment.h"
#include "ident/simulation/system_registry.h"

namespace hydroid {

void check_parameter_set(const ParameterSet& set) {
  const SourceLocation file{set.source_path, 0, 0};
  if (const SystemEntry* entry = find_system(set.model)) {
    const SystemDeclaration& declaration = entry->declaration();
    // A whole-system fit also writes the sensor offsets it estimated, "offset.<output>"
    // (ident/system_fit/system_fit.h): not the system's parameters, but part of its file.
    ParameterSet declared = set;
    declared.parameters.clear();
    for (const Parameter& p : set.parameters) {
      const bool offset = p.name.rfind("offset.", 0) == 0 && declaration.find_output(p.name.substr(7)).has_value();
      if (!offset) declared.parameters.push_back(p);
    }
    // Names, units (against the table's: "bar" on a natural frequency names rad/s), domains.
    check_against_table(declared, declaration.parameters.data(), declaration.parameters.size());
    effects_from(declaration, set.effects, file);
    if (const std::string bad = declaration.structure_problem(set.structure); !bad.empty())
      throw InputError(file, bad);
  }
  // Every model (a fit model's file has no table here): no display unit with a scale.
  for (const Parameter& p : set.parameters) {
    const UnitScale* unit = find_unit(p.unit);
    if (unit != nullptr && unit->factor != 1.0) {
      const SourceLocation where = p.location.line > 0 ? p.location : file;
      throw InputError(where, "parameter '" + p.name + "': unit \"" + p.unit + "\" is not SI (1 " + p.unit + " = " +
                                  fmt::format("{:.10g}", unit->factor) + " " + unit->si_unit +
                                  "); parameter files are SI only and never converted: convert the value");
    }
  }
}

}  // namespace hydroid
