#pragma once
// The "resample" / "derive" / "decimate" keys of a sidecar or of a configuration's experiment entry
// (docs/data.md "Derived signals"), parsed and checked for form; applied by ident/data/derive.h.
//
//   "resample": {"tolerance": 0.05},
//   "derive": [
//     {"name": "F",  "gain": {"of": "vir", "factor": 35.15, "offset": 0.0}, "unit": "N"},
//     {"name": "pL", "difference": ["pA", "pB"]},
//     {"name": "p_sum", "sum": ["pA", "pB"]},
//     {"name": "v",  "derivative": {"of": "y", "order": 1},
//                    "filter": {"type": "butterworth", "order": 4, "cutoff": 30.0}},
//     {"name": "a",  "derivative": {"of": "y", "order": 2},
//                    "filter": {"type": "savitzky_golay", "window": 31, "order": 3}}
//   ],
//   "decimate": 10
//
// Every element remembers where it was written, so errors found when the block is applied (an
// unknown operand, a unit mismatch, a cut-off above Nyquist) name the file, line and key.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ident/core/input_error.h"

namespace hydroid {

class JsonDocument;

enum class DeriveKind { gain, sum, difference, derivative };
enum class DerivativeFilterType { butterworth, savitzky_golay };

struct DerivativeFilter {
  DerivativeFilterType type = DerivativeFilterType::butterworth;
  int order = 0;        ///< Butterworth order of one pass (1..8) or Savitzky-Golay polynomial order
  double cutoff = 0.0;  ///< Butterworth: -3 dB of the zero-phase pair [Hz]
  int window = 0;       ///< Savitzky-Golay: odd number of samples
  SourceLocation where;         ///< the "filter" object
  SourceLocation cutoff_where;  ///< its "cutoff"
};

struct DeriveEntry {
  std::string name;                     ///< the new signal
  DeriveKind kind = DeriveKind::gain;
  std::vector<std::string> operands;    ///< gain/derivative: one; sum/difference: two or more (difference: two)
  std::vector<SourceLocation> operand_where;
  double factor = 1.0;                  ///< gain: result-unit per SI unit of the operand
  double offset = 0.0;                  ///< gain: in the result's unit
  int derivative_order = 0;             ///< derivative: 0 (the filtered signal itself), 1, 2, ...
  DerivativeFilter filter;              ///< derivative only
  std::string unit;                     ///< gain only: the result's unit (ident/data/units.h); "" = SI
  SourceLocation unit_where;
  SourceLocation where;                 ///< the entry
  std::string origin;                   ///< "sidecar" or "configuration", for descriptions
};

struct SignalProcessing {
  bool resample = false;
  double resample_tolerance = 0.0;      ///< largest |step - median| / median accepted
  SourceLocation resample_where;
  std::vector<DeriveEntry> derive;
  int decimate = 1;                     ///< keep every N-th sample after an anti-alias filter; 1 = off
  SourceLocation decimate_where;

  bool empty() const { return !resample && derive.empty() && decimate == 1; }
};

/// Reads the keys "resample", "derive" and "decimate" of `entry` (other keys are the caller's)
/// located at JSON pointer `pointer` of the text `locator` scanned. `origin` names the source in
/// descriptions ("sidecar", "configuration"). Throws InputError at the offending key.
SignalProcessing parse_signal_processing(const nlohmann::json& entry, const std::string& pointer,
                                         const JsonDocument& locator, const std::string& origin);

/// True for the keys parse_signal_processing reads.
bool is_signal_processing_key(const std::string& key);

}  // namespace hydroid
