#pragma once
// The simulation templates of a system type S, named once so that they are compiled once: each
// costs 10-40 s of compilation in every file that instantiates it (RK4 over S, and the Rosenbrock
// reference with S's Jet Jacobian):
//
//   HYDROID_SIMULATION_TEMPLATES(extern template, S)   in a header: files including it link these
//   HYDROID_SIMULATION_TEMPLATES(template, S)          in one .cc: compiles them there
//
// Both inside namespace hydroid. HYDROID_REGISTER_SYSTEM compiles them for the system it
// registers; ident/systems/builtin_system_templates.h declares the built-in systems'.

#include <vector>

#include "ident/simulation/rosenbrock.h"
#include "models/system/rk4.h"

#define HYDROID_SIMULATION_TEMPLATES(declare, Type)                                                            \
  declare SimulationStatus simulate_rk4<Type, double>(const Type&, const double*, const InputSource<double>&,  \
                                                      const std::vector<double>&, const Rk4Options&,           \
                                                      Trajectory<double>*, const double*);                    \
  declare SimulationStatus simulate_rosenbrock<Type>(const Type&, const double*, const InputTable&,            \
                                                     const std::vector<double>&, const RosenbrockOptions&,     \
                                                     Trajectory<double>*, const double*);
