#pragma once
// Named systems for the command line: `hydroid simulate` and `hydroid generate` find a system by
// the "model" of a parameter file ("boom", "actuator", "table") and simulate it with double
// parameters through a type-erased interface. Fits use the concrete system types directly
// (templated on Jet); this registry is only the double/command-line entry point.
//
// A system registers itself from its one registration file, ident/systems/NAME.cc:
//
//   #include "ident/system_fit/fitted_system_registration.h"
//   #include "models/systems/boom.h"
//   HYDROID_REGISTER_FITTED_SYSTEM(boom, hydroid::BoomSystem, "excavator boom, 4/3 valve and cylinder (report)")
//
// (HYDROID_REGISTER_SYSTEM from system_adapter.h for a system that is simulated only). The first
// argument is the file's name. Because hydroid_ident is a static library, a .cc that nothing
// references would be dropped by the linker together with its registration: the build generates
// builtin_systems.cc (ident/CMakeLists.txt), whose builtin_system_anchors() references the anchor
// of every ident/systems/*.cc; the lookups below call it.

#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ident/core/input_error.h"
#include "ident/simulation/rosenbrock.h"
#include "ident/simulation/step_choice.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/trajectory.h"

namespace hydroid {

enum class Integrator { rk4, rosenbrock };

/// "rk4" / "rosenbrock".
const char* integrator_name(Integrator integrator);
/// Throws InputError (at `where`, naming the known integrators) for anything else.
Integrator integrator_from_name(const std::string& name, const SourceLocation& where = {});

struct SimulationOptions {
  Integrator integrator = Integrator::rk4;  ///< fixed-step RK4 (fast, what fits use) or the Rosenbrock reference
  double step = 0.0;                 ///< rk4: largest step [s]; 0 = automatic from the Jacobian eigenvalues
  StepChoiceOptions step_choice;     ///< the automatic rule (stability_limit / |lambda|_max)
  RosenbrockOptions rosenbrock;      ///< reference integrator tolerances
  double divergence_factor = 1e6;    ///< both integrators: |state| > factor x scale = diverged
  bool record_states = false;        ///< also return the states

  std::string Validate() const;
};

/// What a simulation did, for messages and reports.
struct SimulationReport {
  SimulationStatus status;
  Integrator integrator = Integrator::rk4;
  double step = 0.0;                ///< rk4: the step used in a (mean) sample interval [s]; rosenbrock: 0
  int substeps = 0;                 ///< rk4: steps per (mean) sample interval
  bool automatic_step = false;      ///< rk4 step chosen from the eigenvalues
  std::complex<double> fastest_eigenvalue;  ///< when automatic [1/s]
};

/// One system with its effects, mode and structure fixed, simulatable with double parameters.
class SimulatedSystem {
 public:
  virtual ~SimulatedSystem() = default;
  virtual const SystemDeclaration& declaration() const = 0;
  virtual const EffectSet& effects() const = 0;
  virtual const ModeInfo& mode() const = 0;
  /// Every declared structure option with its choice (defaults filled in).
  virtual const StructureChoices& structure() const = 0;

  /// Simulates at `times` (outputs written there). params: declaration().parameters.size() values.
  /// initial_state: optional, else the system's consistent initial state at times.front().
  virtual SimulationReport simulate(const double* params, const InputTable& inputs, const std::vector<double>& times,
                                    const SimulationOptions& options, Trajectory<double>* out,
                                    const double* initial_state = nullptr) const = 0;

  /// The automatic RK4 step for data sampled every `sample_period` seconds.
  virtual StepChoice choose_step(const double* params, const InputTable& inputs, double sample_period,
                                 const StepChoiceOptions& options) const = 0;
};

struct SystemEntry {
  std::string name;                               ///< = declaration().name
  std::string summary;                            ///< one line for --help
  const SystemDeclaration& (*declaration)() = nullptr;
  /// Builds the system; `mode` "" = default, `structure` options not named = their defaults. Throws
  /// InputError for an unsupported effect, mode or structure option / choice.
  std::function<std::unique_ptr<SimulatedSystem>(const EffectSet& effects, const std::string& mode,
                                                 const StructureChoices& structure)>
      create;
};

/// References every ident/systems/*.cc's registration (generated builtin_systems.cc); returns
/// their number. The lookups here and in the system-fit registry call it.
std::size_t builtin_system_anchors();

/// Adds a system (normally through HYDROID_REGISTER_SYSTEM). A second entry with the same name is a
/// bug (std::logic_error). Returns true, for static initialisers.
bool register_system(SystemEntry entry);

/// All registered systems, sorted by name.
std::vector<const SystemEntry*> registered_systems();
/// nullptr if unknown.
const SystemEntry* find_system(const std::string& name);
/// Throws InputError at `where` naming the unknown system and listing the registered ones.
const SystemEntry& require_system(const std::string& name, const SourceLocation& where = {});
/// "actuator, boom, table" (or "(none)").
std::string registered_system_names();

}  // namespace hydroid
