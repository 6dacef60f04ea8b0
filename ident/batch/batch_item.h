#pragma once
// One batch item run in-process: its configuration (the template with the item's recordings), its
// output files, whether they are up to date, and the run itself with its outcome recorded rather
// than thrown, so one bad item does not stop the others.
//
// Outputs, in the manifest's output folder:
//   kind fit:       NAME.params.json            (what `hydroid fit` writes for the same configuration)
//   kind diagnose:  NAME.diagnosis.json          (what `hydroid diagnose --json` writes)
//                   NAME.extended.params.json    (the extended model's parameter file)
// Each is written atomically (ident/io/output_file.h); the last one written is the item's marker:
// an item is up to date when its marker exists and is newer than every input (the template, the
// recordings and their sidecars, start parameter files).

#include <string>
#include <vector>

#include "ident/batch/manifest.h"
#include "ident/fit/fit_config.h"

namespace hydroid::batch {

/// The template `base` with the item's recordings in place of the template's experiment paths
/// (and validation paths, when the item gives them). Paths are stored relative to the template's
/// folder, as if written in a configuration file there, so `hydroid fit` on that file reads the same
/// data and writes the same parameter file. Throws InputError naming the item when its recording
/// count differs from the template's.
fit::FitConfig item_configuration(const BatchManifest& manifest, const fit::FitConfig& base, const BatchItem& item);

/// The item's output files, the marker (written last) at the back.
std::vector<std::string> item_outputs(const BatchManifest& manifest, const BatchItem& item);

/// The files an item's result depends on: the configuration file, its recordings with their
/// sidecars (where present) and its start parameter files.
std::vector<std::string> item_inputs(const fit::FitConfig& config);

/// Whether `marker` exists and is newer than every existing file of `inputs` (a missing input makes
/// the item not up to date: its run reports the missing file).
bool up_to_date(const std::string& marker, const std::vector<std::string>& inputs);

enum class ItemStatus { kDone, kSkipped, kFailed };
/// "done", "skipped", "failed".
const char* to_string(ItemStatus status);

struct ItemOutcome {
  ItemStatus status = ItemStatus::kFailed;
  int exit_class = 0;     ///< as hydroid's exit code: 0 ok, 2 bad input, 3 a fit that failed
  std::string error;      ///< the message `hydroid fit` would print (names the file), "" if ok
  double seconds = 0.0;   ///< wall time of the run (0 when skipped)
  std::string note;       ///< how it came about when not plainly ("retried on rank 2: rank 1 stopped
                          ///< responding while running it"; batch_over_mpi), "" otherwise
};

/// Runs the item unless up to date (or `rerun`) and writes its outputs. Never throws for the item's
/// own problems: an InputError gives exit class 2, a RunFailure or another exception 3.
ItemOutcome run_item(const BatchManifest& manifest, const fit::FitConfig& base, const BatchItem& item,
                     bool rerun = false);

}  // namespace hydroid::batch
