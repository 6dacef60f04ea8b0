#pragma once
// One registration per system: ident/systems/NAME.cc registers the system for simulation and
// generation (the system registry) and, with this macro, for fits and diagnosis (the system-fit
// registry) in one line:
//
//   #include "ident/system_fit/fitted_system_registration.h"
//   #include "models/systems/boom.h"
//   HYDROID_REGISTER_FITTED_SYSTEM(boom, hydroid::BoomSystem, "excavator boom, 4/3 valve and cylinder (report)")
//
// `id` must be the file's name: the build generates builtin_systems.cc, which references the
// anchor of every ident/systems/*.cc so that the static library keeps it (a mismatch is a link
// error naming hydroid::system_anchors::<name>).

// The file also compiles Type's simulation and fit templates (simulation_templates.h,
// fit_templates.h), which ident/systems/builtin_system_templates.h declares for other files.

#include "ident/simulation/system_adapter.h"
#include "ident/system_fit/fit_templates.h"
#include "ident/system_fit/system_fitter.h"

#define HYDROID_REGISTER_FITTED_SYSTEM(id, Type, summary)             \
  HYDROID_REGISTER_SYSTEM(id, Type, summary)                          \
  namespace hydroid {                                                 \
  HYDROID_FIT_TEMPLATES(template, Type)                               \
  }                                                                   \
  namespace hydroid::system_fit_registrations {                       \
  extern const bool id;                                               \
  const bool id = ::hydroid::system_fit::register_system_fit<Type>(); \
  }
