#include "apps/batch_over_mpi.h"

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>

namespace hydroid {
namespace {

// Tags: a worker sends kResult (its last outcome, or "" before its first item); rank 0 answers
// kWork with the next item index, or -1 when none is left.
constexpr int kResult = 1;
constexpr int kWork = 2;
constexpr int kNoMoreWork = -1;
constexpr std::chrono::milliseconds kPollInterval{1};

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed (code " + std::to_string(code) + ")");
}

std::string encode(int index, const batch::ItemOutcome& o) {
  return nlohmann::json{{"index", index},
                        {"status", static_cast<int>(o.status)},
                        {"exit_class", o.exit_class},
                        {"error", o.error},
                        {"seconds", o.seconds}}
      .dump();
}

int decode(const std::string& text, batch::ItemOutcome* o) {
  const nlohmann::json j = nlohmann::json::parse(text);
  o->status = static_cast<batch::ItemStatus>(j.at("status").get<int>());
  o->exit_class = j.at("exit_class").get<int>();
  o->error = j.at("error").get<std::string>();
  o->seconds = j.at("seconds").get<double>();
  return j.at("index").get<int>();
}

std::vector<batch::ItemOutcome> coordinate(const batch::BatchManifest& manifest, int ranks,
                                           const batch::BatchRunOptions& options) {
  const int n = static_cast<int>(manifest.items.size());
  std::vector<batch::ItemOutcome> outcomes(manifest.items.size());
  batch::BatchProgress progress(manifest.items.size(), options.progress);
  int next = 0, finished = 0, stopped = 0;
  while (stopped < ranks - 1) {
    // Open MPI's blocking probe spins on a core; rank 0 would take that core from a worker for the
    // whole batch. Polling every millisecond costs an item at most that much latency.
    MPI_Status status;
    int arrived = 0;
    for (;;) {
      check(MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (arrived) break;
      std::this_thread::sleep_for(kPollInterval);
    }
    int length = 0;
    check(MPI_Get_count(&status, MPI_CHAR, &length), "MPI_Get_count");
    std::string text(static_cast<std::size_t>(length), '\0');
    check(MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (!text.empty()) {
      batch::ItemOutcome outcome;
      const int index = decode(text, &outcome);
      outcomes[static_cast<std::size_t>(index)] = outcome;
      progress.finished(manifest.items[static_cast<std::size_t>(index)], outcome);
      ++finished;
    }
    int work = next < n ? next++ : kNoMoreWork;
    if (work == kNoMoreWork) ++stopped;
    check(MPI_Send(&work, 1, MPI_INT, status.MPI_SOURCE, kWork, MPI_COMM_WORLD), "MPI_Send");
  }
  if (finished != n) throw std::logic_error("MPI batch: " + std::to_string(finished) + " of " + std::to_string(n) + " items reported");
  return outcomes;
}

void work(const batch::BatchManifest& manifest, const fit::FitConfig& base) {
  std::string result;  // empty: asking for the first item
  for (;;) {
    check(MPI_Send(result.data(), static_cast<int>(result.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD), "MPI_Send");
    int index = kNoMoreWork;
    check(MPI_Recv(&index, 1, MPI_INT, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (index == kNoMoreWork) return;
    result = encode(index, batch::run_item(manifest, base, manifest.items[static_cast<std::size_t>(index)]));
  }
}

/// MPI_Init .. MPI_Finalize around the run (also when it throws).
struct MpiSession {
  MpiSession() { check(MPI_Init(nullptr, nullptr), "MPI_Init"); }
  ~MpiSession() { MPI_Finalize(); }
};

int environment_size(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? 0 : std::atoi(value);
}

}  // namespace

bool launched_with_several_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (environment_size(name) > 1) return true;
  return false;
}

std::optional<std::vector<batch::ItemOutcome>> run_items_over_mpi(const batch::BatchManifest& manifest,
                                                                  const fit::FitConfig& base,
                                                                  const batch::BatchRunOptions& options) {
  MpiSession session;
  int rank = 0, ranks = 1;
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &ranks), "MPI_Comm_size");
  if (ranks < 2) return batch::run_items(manifest, base, options);
  try {
    if (rank == 0) return coordinate(manifest, ranks, options);
    work(manifest, base);
  } catch (const std::exception& e) {
    // run_item records every item's own failure, so this is a broken exchange: the other ranks
    // would wait for it forever.
    std::fprintf(stderr, "hydroid: internal error on MPI rank %d: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  return std::nullopt;
}

}  // namespace hydroid
