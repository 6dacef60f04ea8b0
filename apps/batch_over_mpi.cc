#include "apps/batch_over_mpi.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "apps/mpi_session.h"
#include "ident/batch/item_dispatch.h"
#include "ident/core/number_text.h"
#include "ident/core/run_failure.h"

namespace hydroid {
namespace {

// Tags. Worker -> rank 0: kResult (its last outcome, or "" when asking for its first item) and
// kHeartbeat (empty). Rank 0 -> worker: kWork (two ints: the item index or ItemDispatch::kStop, and
// 1 to rerun it even if up to date) and kHeartbeat (empty, while the worker waits for work).
constexpr int kResult = 1;
constexpr int kWork = 2;
constexpr int kHeartbeat = 3;
constexpr std::chrono::milliseconds kPollInterval{1};
using Clock = std::chrono::steady_clock;
using batch::ItemDispatch;

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed (code " + std::to_string(code) + ")");
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// A heartbeat every second, or ten per timeout when that is shorter: a rank is given up only after
/// missing about ten in a row.
std::chrono::duration<double> heartbeat_interval(double timeout) {
  return std::chrono::duration<double>(std::min(1.0, timeout / 10.0));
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

/// The probed message's text (empty for a heartbeat).
std::string receive_text(const MPI_Status& probed) {
  int length = 0;
  check(MPI_Get_count(&probed, MPI_CHAR, &length), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(length), '\0');
  check(MPI_Recv(text.data(), length, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return text;
}

/// Every send, either way, ignores its error (MPI_ERRORS_RETURN): a send to a dead rank may fail
/// or may not, and the silence that follows is what tells the other side.
void send(int rank, int tag, const void* data, int count, MPI_Datatype type) {
  MPI_Send(data, count, type, rank, tag, MPI_COMM_WORLD);
}

void send_heartbeat(int rank) { send(rank, kHeartbeat, nullptr, 0, MPI_CHAR); }

void send_order(const ItemDispatch::Order& order) {
  const int message[2] = {order.item, order.rerun ? 1 : 0};
  send(order.rank, kWork, message, 2, MPI_INT);
}

std::vector<batch::ItemOutcome> coordinate(const batch::BatchManifest& manifest, int ranks,
                                           const batch::BatchRunOptions& options, double timeout) {
  const Clock::time_point start = Clock::now();
  std::vector<int> workers;
  for (int r = 1; r < ranks; ++r) workers.push_back(r);
  ItemDispatch dispatch(manifest.items.size(), workers, timeout, 0.0);
  batch::BatchProgress progress(manifest.items.size(), options.progress);
  auto name = [&](int item) { return manifest.items[static_cast<std::size_t>(item)].name; };
  auto report_finished = [&](std::size_t item) { progress.finished(manifest.items[item], dispatch.outcomes()[item]); };
  const double beat = heartbeat_interval(timeout).count();
  double last_beat = 0.0;
  while (!dispatch.over()) {
    // Every message that has arrived before any rank is judged silent: rank 0 itself may have been
    // descheduled for a while, and the messages waiting meanwhile show who is alive.
    bool any = false;
    for (;;) {
      MPI_Status status;
      int arrived = 0;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (!arrived) break;
      any = true;
      const std::string text = receive_text(status);
      dispatch.heard(status.MPI_SOURCE, seconds_since(start));
      if (status.MPI_TAG != kResult) continue;
      if (text.empty()) {
        dispatch.ready(status.MPI_SOURCE);
        continue;
      }
      batch::ItemOutcome outcome;
      const int index = decode(text, &outcome);
      if (dispatch.finished(status.MPI_SOURCE, static_cast<std::size_t>(index), outcome))
        report_finished(static_cast<std::size_t>(index));
    }
    for (const ItemDispatch::Order& order : dispatch.orders()) {
      if (order.rerun && options.progress != nullptr)
        *options.progress << "batch: retrying " << name(order.item) << " on rank " << order.rank << "\n" << std::flush;
      send_order(order);
    }
    for (const ItemDispatch::Loss& loss : dispatch.lose_silent(seconds_since(start))) {
      if (options.progress != nullptr) {
        std::ostream& out = *options.progress;
        out << "batch: rank " << loss.rank << " lost: silent for more than " << message_number(timeout, 3) << " s";
        if (loss.item < 0) {
          out << " (no item lost)";
        } else if (loss.retried) {
          out << " while running " << name(loss.item) << ", which goes to the next free rank";
        } else {
          out << " while running " << name(loss.item) << ", lost before with another rank: failed";
        }
        out << "\n" << std::flush;
      }
      // A rank that was only slow stops after its item (a dead one never reads this).
      send_order({loss.rank, ItemDispatch::kStop, false});
      if (loss.item >= 0 && !loss.retried) report_finished(static_cast<std::size_t>(loss.item));
    }
    if (seconds_since(start) - last_beat >= beat) {
      for (int rank : dispatch.waiting()) send_heartbeat(rank);
      last_beat = seconds_since(start);
    }
    if (!any) std::this_thread::sleep_for(kPollInterval);
  }
  for (std::size_t item : dispatch.abandon()) report_finished(item);
  return dispatch.outcomes();
}

/// The next order from rank 0, heartbeats going out meanwhile. Throws RunFailure when rank 0 has
/// sent nothing (no order, no heartbeat) for longer than `timeout` seconds.
ItemDispatch::Order wait_for_order(int rank, double timeout) {
  const std::chrono::duration<double> beat = heartbeat_interval(timeout);
  Clock::time_point heard = Clock::now(), beaten = Clock::now();
  for (;;) {
    MPI_Status status;
    int arrived = 0;
    check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
    if (arrived && status.MPI_TAG == kWork) {
      int message[2] = {ItemDispatch::kStop, 0};
      check(MPI_Recv(message, 2, MPI_INT, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
      return {rank, message[0], message[1] != 0};
    }
    if (arrived) {
      receive_text(status);
      heard = Clock::now();
      continue;
    }
    if (seconds_since(heard) > timeout)
      throw RunFailure("MPI rank " + std::to_string(rank) + ": rank 0, which hands out the items, sent nothing for " +
                       "more than " + message_number(timeout, 3) + " s (--rank-timeout); ending the job");
    if (Clock::now() - beaten >= beat) {
      send_heartbeat(0);
      beaten = Clock::now();
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

void work(const batch::BatchManifest& manifest, const fit::FitConfig& base, int rank, double timeout) {
  const std::chrono::duration<double> beat = heartbeat_interval(timeout);
  std::string result;  // empty: asking for the first item
  for (;;) {
    send(0, kResult, result.data(), static_cast<int>(result.size()), MPI_CHAR);
    const ItemDispatch::Order order = wait_for_order(rank, timeout);
    if (order.item == ItemDispatch::kStop) return;
    // The item on its own thread, MPI on this one (MPI_THREAD_FUNNELED): the heartbeats go out
    // however long the item takes.
    const batch::BatchItem& item = manifest.items[static_cast<std::size_t>(order.item)];
    std::future<batch::ItemOutcome> running =
        std::async(std::launch::async, [&] { return batch::run_item(manifest, base, item, order.rerun); });
    while (running.wait_for(beat) != std::future_status::ready) send_heartbeat(0);
    result = encode(order.item, running.get());
  }
}

bool open_mpi_recovery_enabled() {
  const char* recovery = std::getenv("OMPI_MCA_orte_enable_recovery");
  return recovery != nullptr && (std::string(recovery) == "1" || std::string(recovery) == "true");
}

/// Before MPI_Init: after a rank died, MPI_Finalize's barrier (a PMIx fence over every rank) now
/// and then waits for it forever: 2 of 8 runs with rank 1 killed (Open MPI 4.1.4,
/// --enable-recovery), 0 of 25 without the barrier. Rank 0 finalizes once it has every result and
/// has sent each live worker its stop order, so hydroid needs no barrier there. Only under recovery
/// (without it a death ends the job anyway), and not over the user's own setting.
void skip_finalize_barrier_under_recovery() {
  if (open_mpi_recovery_enabled()) ::setenv("OMPI_MCA_async_mpi_finalize", "1", 0);
}

}  // namespace

bool exit_code_hidden_by_launcher() { return open_mpi_recovery_enabled(); }

std::optional<std::vector<batch::ItemOutcome>> run_items_over_mpi(const batch::BatchManifest& manifest,
                                                                  const fit::FitConfig& base,
                                                                  const batch::BatchRunOptions& options,
                                                                  double rank_timeout) {
  skip_finalize_barrier_under_recovery();
  // Errors returned rather than fatal, so that a send to a dead rank does not end the job.
  MpiSession session(true);
  const int rank = session.rank(), ranks = session.size();
  if (ranks < 2) return batch::run_items(manifest, base, options);
  try {
    if (rank == 0) return coordinate(manifest, ranks, options, rank_timeout);
    work(manifest, base, rank, rank_timeout);
  } catch (const RunFailure& e) {
    // Rank 0 is gone. MPI_Finalize would wait for it forever; MPI_Abort ends the job.
    std::fprintf(stderr, "hydroid: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  } catch (const std::exception& e) {
    // run_item records every item's own failure, so this is a broken exchange: the other ranks
    // would wait for it forever.
    std::fprintf(stderr, "hydroid: internal error on MPI rank %d: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  return std::nullopt;
}

}  // namespace hydroid
