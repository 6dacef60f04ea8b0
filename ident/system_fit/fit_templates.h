#pragma once
// The fit templates of a system type S, named once so that they are compiled once (the fit
// model's virtuals, and the shooting cost with its eight Jet widths: 50-110 s of compilation for
// a built-in system):
//
//   HYDROID_FIT_TEMPLATES(extern template, S)   in a header: files including it link these
//   HYDROID_FIT_TEMPLATES(template, S)          in one .cc: compiles them there
//
// Both inside namespace hydroid. HYDROID_REGISTER_FITTED_SYSTEM compiles them for the system it
// registers; ident/systems/builtin_system_templates.h declares the built-in systems'.

#include "ident/system_fit/system_fitter.h"

#define HYDROID_FIT_TEMPLATES(declare, Type)     \
  declare class system_fit::ShootingCost<Type>;   \
  declare class system_fit::SystemFitModel<Type>; \
  declare system_fit::SystemFitOutcome system_fit::fit_system<Type>(const system_fit::SystemFitSetup&);
