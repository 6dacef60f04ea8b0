#pragma once
// The summary of a batch, read back from the items' output files (so an item skipped as up to date
// appears with the values it was fitted with), written to the output folder as
//   summary.csv     one row per item: keys, status, exit class, output file, verdict (diagnose),
//                   each summary parameter's value and standard error (SI), error message, note
//                   (how the item came about when not plainly: a retry after a lost MPI rank)
//   summary.json    the same rows, the trends per parameter and rig, and "drifting": the
//                   parameters and rigs whose slope is beyond drift_sigma standard errors
// and the command adds summary/, the HTML page (ident/report/from_batch.h): trends with error bars,
// slopes, the items.
// CSV cells holding ',', '"' or a line break are quoted ("" inside), numbers in shortest round-trip form.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/batch/batch_item.h"
#include "ident/batch/manifest.h"
#include "ident/batch/parameter_trend.h"

namespace hydroid::batch {

struct SummaryValue {
  std::optional<double> value;           ///< SI; empty = not in the item's file
  std::optional<double> standard_error;  ///< SI; empty = not estimated
  std::string unit;
};

struct SummaryRow {
  BatchItem item;
  ItemOutcome outcome;
  std::string output;               ///< the item's parameter file (kind diagnose: extended model's)
  std::string verdict;              ///< kind diagnose: the diagnosis verdict
  std::vector<SummaryValue> values; ///< per manifest summary parameter
};

struct BatchSummary {
  BatchKind kind = BatchKind::kFit;
  std::vector<std::string> parameters;  ///< the manifest's summary parameters
  double drift_sigma = 3.0;
  std::vector<SummaryRow> rows;         ///< manifest item order
  std::vector<ParameterTrend> trends;   ///< per parameter (manifest order), then rig (name order)
  std::size_t done = 0, skipped = 0, failed = 0;
  /// The worst failed item's exit class (3 above 2); 0 when none failed.
  int exit_code() const;
};

/// Rows from the outcomes (in item order) and the items' files. An output that cannot be read back
/// turns its item into a failure (exit class 2, the reader's message). Trends over the items that
/// have the parameter, per rig (items without a rig form the group "").
BatchSummary summarise(const BatchManifest& manifest, const std::vector<ItemOutcome>& outcomes);

std::string summary_csv(const BatchSummary& summary);
nlohmann::ordered_json summary_json(const BatchSummary& summary);
/// "cylinder.leakage_coefficient on rig B (+4.1e-12 m^3/(s Pa) per day, 12 standard errors)", one per drift.
std::vector<std::string> drift_lines(const BatchSummary& summary);

/// Writes summary.csv and summary.json into the manifest's output folder (replacing earlier ones).
void write_summary(const BatchSummary& summary, const BatchManifest& manifest);

}  // namespace hydroid::batch
