#pragma once
// Report of a diagnosis (ident/diagnosis/diagnose.h): what `hydroid diagnose --report` shows.
// The diagnosis knows nothing of reports; this adapter reads its result.

#include <string>

#include "ident/diagnosis/diagnose.h"
#include "ident/report/report_data.h"

namespace hydroid {

/// ReportData of kind kDiagnosis: the ten-second summary, the first round's diagnostics with a
/// scatter (at most 8), every round's candidates (validation fit % before and after, ΔBIC, the
/// accepted one recommended) and validation data simulated before and after the accepted effects.
/// Parameters and provenance are the caller's (the command knows the files and configuration).
ReportData diagnosis_report(const diagnosis::DiagnosisResult& result, const std::string& title);

}  // namespace hydroid
