#pragma once
// Parameter names before one name per parameter (issue 15 item 3). Component fits and frequency
// stages wrote table names ("valve_delay", "nominal_flow_PA", "static_force", "table_mass"); they
// now write the "component.field" names the systems declare ("valve.delay", "valve.nominal_flow_PA",
// "friction.static_force", "table.mass"), so one file starts, fixes or informs any fit without
// renaming. Files with the old names are still read: their names are translated with a
// deprecation note.

#include <string>
#include <vector>

#include "ident/params/parameter_set.h"

namespace hydroid {

/// The current name of `name` if it is an old component-fit name of a file of model `model`
/// (opening tables' "log_increment_k", "spool_k", "opening_k" are "opening_PA.log_increment_k"
/// in a file of model "opening_table_PA"); "" when `name` is not an old name.
std::string current_parameter_name(const std::string& model, const std::string& name);

/// What to suggest for a configuration's unknown parameter `name` among `known` (model `model`):
/// " (did you mean \"N\"?)" for the nearest known name; for an old name, its current one
/// (" (its name is now \"friction.static_force\" ...)"); else the known name whose field (after
/// its last '.') is nearest ("coulomb_forse" -> "friction.coulomb_force"); "" when none is close.
std::string parameter_name_suggestion(const std::string& name, const std::vector<std::string>& known,
                                      const std::string& model);

/// Renames `set`'s old names (parameters and the correlation block) to the current ones and appends
/// one deprecation note naming the file and the renamed parameters to `notes` (if any were).
void translate_legacy_names(ParameterSet* set, std::vector<std::string>* notes);

}  // namespace hydroid
