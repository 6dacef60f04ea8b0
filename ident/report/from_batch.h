#pragma once
// A batch summary (ident/batch/batch_summary.h) as report data: kind batch, one trend series per
// parameter and rig (value, standard error, the fitted line, drift), the table of items (status,
// diagnosis verdict, summary parameters, error) and a one-line summary naming the drifts.

#include "ident/batch/batch_summary.h"
#include "ident/batch/manifest.h"
#include "ident/report/report_data.h"

namespace hydroid {

ReportData batch_report(const batch::BatchSummary& summary, const batch::BatchManifest& manifest);

}  // namespace hydroid
