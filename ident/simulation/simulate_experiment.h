#pragma once
// From files to a simulation and back: a parameter set (ident/params/parameter_set.h) gives the
// system, its effects and its flat parameter vector; an experiment (ident/data/experiment.h) gives
// the input signals by their standard names; the result is an experiment whose signals are the
// system's declared outputs. `hydroid simulate` is this plus file I/O.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/system_registry.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"

namespace hydroid {

/// Every declared parameter in declaration order, from `set`. The set is first checked against the
/// declaration's table (unknown names with the nearest known one, units, domains; one InputError
/// naming the file and line of each problem). A declared parameter missing from the set takes the
/// table default when `use_defaults`, else one InputError lists every missing name.
std::vector<double> flat_parameters(const SystemDeclaration& declaration, const ParameterSet& set, bool use_defaults);

/// The effects switched on (true) in `effects`. InputError at `where` for a name that is not an
/// effect (listing every effect) or one the system does not support (listing the supported ones).
EffectSet effects_from(const SystemDeclaration& declaration, const std::map<std::string, bool>& effects,
                       const SourceLocation& where);

/// The input table of `mode` from the experiment's signals (SI, by standard name). Inputs the mode
/// does not read are left empty. InputError naming the experiment's file, the missing signal and
/// the system when a needed signal is absent.
InputTable input_table_from(const SystemDeclaration& declaration, const ModeInfo& mode, const Experiment& experiment);

/// The system a parameter set names, built with its effects, `mode` ("" = default) and its
/// "structure" with `structure`'s choices over it. InputError naming the file for an unknown system,
/// effect, mode or structure option / choice.
std::unique_ptr<SimulatedSystem> system_for(const ParameterSet& set, const std::string& mode,
                                            const StructureChoices& structure = {});

struct SimulationResult {
  Experiment experiment;     ///< time of the input experiment; one signal per declared output (SI)
  SimulationReport report;   ///< status, integrator, step
};

/// Simulates `system` with `params` on the inputs of `input` at its sample times. A failed status
/// is returned in report (the experiment then holds the samples before the failure).
SimulationResult simulate_experiment(const SimulatedSystem& system, const std::vector<double>& params,
                                     const Experiment& input, const SimulationOptions& options);

/// "rk4, automatic step 2e-05 s (50 substeps per sample; fastest eigenvalue -1e+05 1/s)" etc.
std::string describe(const SimulationReport& report);

}  // namespace hydroid
