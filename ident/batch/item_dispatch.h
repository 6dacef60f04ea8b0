#pragma once
// Rank 0's bookkeeping when `mpirun -n N hydroid batch` hands the items to worker ranks that may
// die (apps/batch_over_mpi.cc moves the messages; this class decides, free of MPI, so its rules
// are tested on their own in tests/batch/item_dispatch_test.cc):
//  - items go out in manifest order, one at a time, to whichever worker is free; an item lost with
//    its rank goes out again before the others (a retry, run even if its files look up to date:
//    the lost rank may have written them and died before reporting);
//  - a worker that has sent nothing (result, heartbeat) for longer than the timeout is lost: it gets
//    no more items and is no longer waited for; its item is retried once on another rank and fails
//    (exit class 3, naming both ranks) when that rank is lost too;
//  - a result from a lost rank counts when its item has not finished otherwise (the rank was slow,
//    not dead); a second result for an item (the retry finished as well) is ignored: both runs
//    wrote the same files, atomically;
//  - when no worker is left, the items not yet run fail (exit class 3).
// Times are seconds on any monotonic clock.

#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include "ident/batch/batch_item.h"

namespace hydroid::batch {

class ItemDispatch {
 public:
  /// `items` items for the worker ranks `workers`, lost after `timeout` seconds of silence, all
  /// last heard at `now`.
  ItemDispatch(std::size_t items, const std::vector<int>& workers, double timeout, double now);

  /// Any message from `rank` at `now`: it is alive (a lost rank stays lost).
  void heard(int rank, double now);
  /// `rank` asks for its first item.
  void ready(int rank);
  /// `rank` reports `item`'s outcome and asks for the next item (unless lost). True when the
  /// outcome counts: the item had not finished before.
  bool finished(int rank, std::size_t item, const ItemOutcome& outcome);

  struct Order {
    int rank = 0;
    int item = kStop;    ///< the item to run, or kStop: no more work, end
    bool rerun = false;  ///< a retry: run it even if its files are up to date
  };
  static constexpr int kStop = -1;
  /// The next item for each free worker, in rank order, and kStop for the free workers once every
  /// item has finished. A free worker gets nothing while items are still running elsewhere (one of
  /// them may come back for a retry).
  std::vector<Order> orders();

  struct Loss {
    int rank = 0;
    int item = -1;         ///< the item it was running, -1 if it was waiting for one
    bool retried = false;  ///< the item goes out again (else it failed: its second lost rank)
  };
  /// The workers silent for longer than the timeout at `now`, now lost.
  std::vector<Loss> lose_silent(double now);

  /// No worker left to wait for: every one stopped or lost.
  bool over() const;
  /// Once over(): the items no worker was left to run, now failed.
  std::vector<std::size_t> abandon();

  /// Workers waiting for an order (rank 0 tells them it is still there).
  std::vector<int> waiting() const;
  bool lost(int rank) const;
  const std::vector<ItemOutcome>& outcomes() const { return outcomes_; }
  std::size_t unfinished() const { return outcomes_.size() - finished_count_; }

 private:
  enum class State { kWaiting, kStarting, kRunning, kStopped, kLost };
  struct Worker {
    int rank = 0;
    State state = State::kStarting;
    std::size_t item = 0;  ///< when kRunning
    double last_heard = 0.0;
  };
  Worker* find(int rank);
  const Worker* find(int rank) const;
  /// "rank 1", "ranks 1 and 2", "ranks 1, 2 and 4".
  static std::string ranks_text(const std::vector<int>& ranks);

  double timeout_;
  std::vector<Worker> workers_;
  std::deque<std::size_t> pending_;
  std::vector<ItemOutcome> outcomes_;
  std::vector<bool> finished_;
  std::vector<std::vector<int>> lost_with_;  ///< per item, the ranks lost while running it
  std::size_t finished_count_ = 0;
};

}  // namespace hydroid::batch
