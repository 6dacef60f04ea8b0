#pragma once
// An experiment: one recorded (or generated) run, every signal in SI units on a common time base.
// The data contract (README "Data contract") is enforced by the loaders; this struct is what every
// fit, simulation and diagnosis reads. Signals are addressed by name, never by column index.

#include <map>
#include <string>
#include <vector>

namespace hydroid {

struct Signal {
  std::string name;           ///< standard name after mapping (u, x, pS, pT, pA, pB, y, v, a, F, qA, qB, theta, theta_ref) or the file's own
  std::string source_column;  ///< column (or .mat field) it was read from
  std::string file_unit;      ///< unit in the file before conversion ("" = SI already)
  std::vector<double> values; ///< SI, one per time sample
};

struct Experiment {
  std::string path;           ///< file as given by the user
  std::string description;    ///< from the sidecar, may be empty
  std::string rig;            ///< from the sidecar, may be empty
  std::string sha256;         ///< content hash of the data file, for provenance
  std::vector<double> time;   ///< t [s], strictly increasing
  std::vector<Signal> signals;

  bool uniform_sampling = false;  ///< all steps within 1e-6 relative of the mean step
  double sample_period = 0.0;     ///< mean step [s]

  std::size_t size() const { return time.size(); }
  const Signal* find(const std::string& name) const;
  /// The named signal's values; throws InputError naming this file, the signal, and `needed_by`.
  const std::vector<double>& require(const std::string& name, const std::string& needed_by) const;
  /// Throws InputError naming this file if sampling is not uniform and `method` needs it.
  void require_uniform_sampling(const std::string& method) const;
};

struct LoadOptions {
  /// file column (or .mat field) -> signal name; overrides the sidecar's "columns".
  std::map<std::string, std::string> column_map;
  /// file column -> unit; overrides the sidecar's "units".
  std::map<std::string, std::string> units;
  /// .mat only: the struct variable to read (e.g. "data1"); empty = top-level variables or the only struct.
  std::string mat_variable;
};

/// Loads a .csv (with optional NAME.json sidecar) or a .mat file. Throws InputError with file,
/// line and column for every violation of the data contract.
Experiment load_experiment(const std::string& path, const LoadOptions& options = {});

}  // namespace hydroid
