#pragma once
// Running every item of a manifest on a pool of threads (in-process: each item is a library call to
// the fit or diagnosis engine). Items are handed out in manifest order to whichever thread is free,
// so a long item does not hold up the rest; each item's outputs depend only on the item, so the
// files are the same for any number of threads.

#include <chrono>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "ident/batch/batch_item.h"
#include "ident/batch/manifest.h"
#include "ident/fit/fit_config.h"

namespace hydroid::batch {

struct BatchRunOptions {
  int jobs = 1;                     ///< items run at the same time, >= 1
  std::ostream* progress = nullptr; ///< one line per finished item (done / failed / remaining, ETA); null = silent
};

/// Counts of finished items and the progress line each gives ("batch: 7/24 (6 done, 0 skipped,
/// 1 failed), 17 remaining, ETA 9.8 s; NAME done in 1.1 s"). The ETA is the elapsed time per item
/// that ran (skipped items cost next to nothing) times the items remaining. Thread-safe.
class BatchProgress {
 public:
  BatchProgress(std::size_t total, std::ostream* out);
  void finished(const BatchItem& item, const ItemOutcome& outcome);

 private:
  std::mutex mutex_;
  std::size_t total_;
  std::ostream* out_;
  std::chrono::steady_clock::time_point start_;
  std::size_t done_ = 0, skipped_ = 0, failed_ = 0;
};

/// Outcomes in manifest item order.
std::vector<ItemOutcome> run_items(const BatchManifest& manifest, const fit::FitConfig& base,
                                   const BatchRunOptions& options);

/// "12 s", "3 min 05 s", "1 h 02 min": a duration for the progress line.
std::string format_duration(double seconds);

}  // namespace hydroid::batch
