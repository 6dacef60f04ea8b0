#pragma once
// Where a set of independent tasks runs (a diagnosis round's candidate refits, a multistart's
// starts): on this process's threads by default, or spread over processes by a runner that the
// caller injects (apps/ gives an MPI one under mpirun; MPI stays out of hydroid::ident). The task
// writes its result into the caller's state; a runner that runs task i in another process brings
// that result here through `encode` (there) and `decode` (here), so that every process ends with
// the same state as a run of every task in this one, and the caller reduces it in index order.

#include <cstddef>
#include <functional>
#include <string>

namespace hydroid {

struct SharedTasks {
  std::size_t count = 0;  ///< tasks 0 .. count-1
  int threads = 1;        ///< threads of each process running them (>= 1)
  /// Runs task i and stores its result. Must not throw (catch inside and record the failure).
  std::function<void(std::size_t i)> run;
  /// Task i's stored result as bytes that decode restores exactly (every double to the bit).
  std::function<std::string(std::size_t i)> encode;
  /// Stores task i's result from encode's bytes (of the process that ran it).
  std::function<void(std::size_t i, const std::string& bytes)> decode;
};

class TaskRunner {
 public:
  virtual ~TaskRunner() = default;
  /// Runs every task somewhere; on return each task's result is stored in this process (run here,
  /// or decoded here). Every process taking part calls it with the same tasks in the same order.
  virtual void run(const SharedTasks& tasks) const = 0;
};

/// `runner`->run(tasks), or without a runner (null) every task on this process's tasks.threads
/// threads (parallel_for); encode and decode are then not called and may be empty.
void run_tasks(const TaskRunner* runner, const SharedTasks& tasks);

}  // namespace hydroid
