#pragma once
// The mismatch matrix of issue 14 (item 1): diagnosis cases whose data come from the reference
// simulators (boom_reference.h, actuator_reference.h), fitted with hydroid's standard systems.
//
// Each case: the rig with its hidden effect(s) on (truth in hydroid's parameter names), an
// estimation and a separate validation recording (commands held at the record rate, pressures
// through the anti-alias filters, seeded noise), written as a user's files and read as `hydroid
// diagnose CONFIG` reads them: NAME.csv with a sidecar (noise, "hold": {"u": "zero_order"}), the
// rig's data sheet as the nominal parameter file (every parameter hydroid's system declares, at the
// reference's nominal value), and a configuration with the baseline (no effects, the same free
// parameters as today's matrix, tests/testing/synthetic_case.h). The boom's configuration also
// says "opening_interpolation": "linear" and, per experiment, "initial_state" with the chambers'
// pressures at the first sample (issue 14 items 5-6; see mismatch_case.cc for why). Records as
// today's matrix: the actuator 2 s at 400 Hz (the slew case 1.5 s at 2 kHz with step doublets),
// the boom 3 s at 250 Hz.
//
// The cases of the matrix are one table (mismatch_cases()); the tests pick rows by name
// (tests/diagnosis: a subset in the default label; tests/diagnosis_long: the rest).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tests/testing/synthetic_case.h"

namespace hydroid::diagnosis::testing {

/// A quantity a case asserts: a parameter, or a combination the data fix when its parts trade off.
struct Quantity {
  std::string label;  ///< "friction.coulomb_force", "series loss coefficient Kl", ...
  /// The quantity from parameter values (the reference's truth, or the extended fit's estimate).
  std::function<double(const std::function<double(const std::string&)>& value)> of;
};

/// One row of the mismatch matrix.
struct MismatchSpec {
  std::string name;                     ///< "boom coulomb", "actuator control"
  std::string rig;                      ///< "boom" or "actuator"
  std::vector<Effect> hidden;           ///< empty: a control
  std::map<std::string, double> truth;  ///< hidden effects' parameters (hydroid names)
  std::uint64_t seed = 1;
  double input_scale = 1.0;             ///< of the standard commands (flow effects need more flow)
  bool closed_loop = false;             ///< boom: P control on theta_ref staircases
  bool step_doublets = false;           ///< actuator slew case: 1.5 s at 2 kHz with step doublets
  std::vector<Quantity> asserted;       ///< empty: every truth parameter
  int max_accepted = 1;
  /// Why the row cannot pass, as docs/diagnose.md's "Mismatch matrix" explains it (which effect the
  /// mismatch imitates); empty: it must pass. Such a row is checked all the same: failing checks
  /// skip it with the limit and the checks named, passing ones say the limit no longer shows.
  std::string known_limit;
};

/// The whole matrix (every effect of both rigs, two-effect cases, controls).
const std::vector<MismatchSpec>& mismatch_cases();
/// The row named `name` (std::out_of_range listing the names otherwise).
const MismatchSpec& mismatch_spec(const std::string& name);

/// The rows the default label runs (tests/diagnosis/mismatch_subset_test.cc: a control of each rig
/// and an actuator effect); tests/diagnosis_long runs every other row.
const std::vector<std::string>& default_label_cases();

/// `name` as a GoogleTest parameter name (letters, digits, '_').
std::string test_name(const std::string& name);

/// The reference's value of a hydroid parameter in a case: truth, else the rig's nominal value.
double reference_value(const MismatchSpec& spec, const std::string& name);

/// The case: recordings from the reference and the baseline setup read from its files (see header).
Case mismatch_case(const MismatchSpec& spec);

/// Record lengths and rates of the matrix.
struct RecordShape {
  double duration, rate;
};
RecordShape record_shape(const MismatchSpec& spec);

/// Runs the diagnosis of a case (the `candidates`, empty = the whole library) and checks it as
/// today's matrix does (case_checks.h): for an effect case the hidden effect(s) accepted, the first
/// named first and significant, half the validation gap to the noise floor closed, every asserted
/// quantity within `tolerance` (relative) of the truth; for a control nothing accepted and no
/// "missing" verdict. Prints the summary and one row of the docs/diagnose.md "Mismatch matrix"
/// table. A row with a known limit is skipped when its checks fail (MismatchSpec::known_limit).
void run_and_check(const MismatchSpec& spec, double tolerance, const std::vector<Effect>& candidates = {});

}  // namespace hydroid::diagnosis::testing
