#pragma once
// A candidate refit's outcome as bytes, for a diagnosis whose candidates run in other processes
// (ident/core/task_runner.h): the CandidateResult (model, parameter file, statistics, restarts),
// the residual data its diagnostics would read if it were accepted, and its progress line. CBOR
// (nlohmann::json::to_cbor) stores each double as IEEE binary64 (or binary32 when that is exact),
// NaN and infinities included, so decode gives back every value to the bit (but a NaN's sign).

#include <string>
#include <vector>

#include "ident/diagnosis/diagnose.h"
#include "ident/diagnosis/diagnostics.h"

namespace hydroid::diagnosis {

struct CandidateOutcome {
  CandidateResult result;
  std::vector<DiagnosticData> diagnostics;
  std::string progress_line;  ///< what the process that ran it logged ("" when silent)
};

std::string encode_candidate(const CandidateOutcome& outcome);

/// Throws std::runtime_error for bytes encode_candidate did not write.
CandidateOutcome decode_candidate(const std::string& bytes);

}  // namespace hydroid::diagnosis
