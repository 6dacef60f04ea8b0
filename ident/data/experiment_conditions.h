#pragma once
// How an experiment was run, where a configuration's experiment entry states it (read by
// whole-system fits and `hydroid diagnose`, ident/system_fit/system_fit.h): the operating mode of
// the system, inputs held constant over the record, and the state at the first sample. So a
// closed-loop staircase and an open-loop pulse test of one rig can be fitted (and diagnosed) together.
//
// Names are the system's declared ones, values SI; they are checked against the system when the
// experiment is prepared for it (unknown names and units of the wrong dimension are InputErrors
// located at the entry's key).

#include <map>
#include <string>

namespace hydroid {

/// A value converted to SI, with the SI unit of the unit it was given in.
struct SiQuantity {
  double value = 0.0;   ///< SI
  std::string si_unit;  ///< SI unit of the given unit ("bar" -> "Pa"); "" = given as a plain SI number
};

struct ExperimentConditions {
  /// The system's operating mode ("open_loop", "closed_loop"); "" = the fit's "mode" option, else
  /// the system's default mode.
  std::string mode;
  /// Input -> value held constant over the record; over a recorded column of that input and over
  /// the fit's "inputs" option.
  std::map<std::string, SiQuantity> constant_inputs;
  /// State -> value replacing that state of the system's consistent initial state at the first
  /// sample; empty = "at_rest" (the consistent initial state itself).
  std::map<std::string, SiQuantity> initial_state;

  bool empty() const { return mode.empty() && constant_inputs.empty() && initial_state.empty(); }
};

}  // namespace hydroid
