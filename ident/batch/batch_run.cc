#include "ident/batch/batch_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "ident/core/parallel_for.h"

namespace hydroid::batch {

BatchProgress::BatchProgress(std::size_t total, std::ostream* out)
    : total_(total), out_(out), start_(std::chrono::steady_clock::now()) {}

void BatchProgress::finished(const BatchItem& item, const ItemOutcome& outcome) {
  std::lock_guard<std::mutex> lock(mutex_);
  switch (outcome.status) {
    case ItemStatus::kDone: ++done_; break;
    case ItemStatus::kSkipped: ++skipped_; break;
    case ItemStatus::kFailed: ++failed_; break;
  }
  if (out_ == nullptr) return;
  const std::size_t finished = done_ + skipped_ + failed_;
  const std::size_t remaining = total_ - finished;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t ran = done_ + failed_;
  std::string eta = "ETA -";
  if (remaining == 0) {
    eta = "total " + format_duration(elapsed);
  } else if (ran > 0) {
    eta = "ETA " + format_duration(elapsed / static_cast<double>(ran) * static_cast<double>(remaining));
  }
  *out_ << "batch: " << finished << "/" << total_ << " (" << done_ << " done, " << skipped_ << " skipped, " << failed_
        << " failed), " << remaining << " remaining, " << eta << "; " << item.name << " " << to_string(outcome.status);
  if (outcome.status != ItemStatus::kSkipped) *out_ << " in " << format_duration(outcome.seconds);
  *out_ << "\n" << std::flush;
}

std::string format_duration(double seconds) {
  char buffer[48];
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "-";
  if (seconds < 10.0) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else if (seconds < 60.0) {
    std::snprintf(buffer, sizeof buffer, "%.0f s", seconds);
  } else if (seconds < 3600.0) {
    const long s = std::lround(seconds);
    std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60.0);
    std::snprintf(buffer, sizeof buffer, "%ld h %02ld min", m / 60, m % 60);
  }
  return buffer;
}

std::vector<ItemOutcome> run_items(const BatchManifest& manifest, const fit::FitConfig& base,
                                   const BatchRunOptions& options) {
  const std::size_t n = manifest.items.size();
  std::vector<ItemOutcome> outcomes(n);
  BatchProgress progress(n, options.progress);
  parallel_for(n, options.jobs, [&](std::size_t i) {
    outcomes[i] = run_item(manifest, base, manifest.items[i]);
    progress.finished(manifest.items[i], outcomes[i]);
  });
  return outcomes;
}

}  // namespace hydroid::batch
