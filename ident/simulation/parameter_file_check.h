#pragma once
// The one check of a parameter file's contents that every reader makes (read_parameter_set calls
// it, so simulate, export, generate, tune, fit start files and the frequency fit agree):
//  - every unit is SI: a known display unit with a scale ("bar", "mm", "deg", "l/min") is refused,
//    since parameter files are never converted (README "Parameter files");
//  - a file of a registered system (boom, actuator, ...) is checked against the system's
//    declaration: parameter names (an unknown name gets the nearest known one), units and domains
//    (check_against_table), effects and structure options; "offset.<output>" entries (sensor
//    offsets a whole-system fit writes) are allowed.
// Files of fit models that are not systems (friction, valve_dynamics, ...) are checked by the fit
// that reads them against the model's table.

#include "ident/params/parameter_set.h"

namespace hydroid {

/// Throws InputError at the offending parameter's key (file:line:column), listing every problem.
void check_parameter_set(const ParameterSet& set);

}  // namespace hydroid
