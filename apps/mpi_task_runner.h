#pragma once
// `mpirun -n N hydroid diagnose` / `hydroid fit`: a TaskRunner (ident/core/task_runner.h) that
// spreads a set of tasks over the MPI ranks. Every rank runs the same command and reaches each
// set of tasks in the same order; task i runs on rank i mod N (a static split: the tasks of a set
// are a diagnosis round's candidate refits, ordered by the diagnostics, or a multistart's starts),
// on that rank's threads; then every rank's results go to every rank (MPI_Allgatherv of the encoded
// results) and are decoded in task order, so that all ranks go on with the same state.
//
// A set reached from inside a task (a fit's multistart within a candidate refit) runs on the
// threads of the rank that runs the task: only the thread that made the MpiSession makes MPI calls,
// and only for the outermost set, which every rank reaches.
//
// No fault tolerance: a rank that dies ends the job (unlike hydroid batch, apps/batch_over_mpi.h).

#include <thread>

#include "ident/core/task_runner.h"

namespace hydroid {

class MpiTaskRunner final : public TaskRunner {
 public:
  /// Over MPI_COMM_WORLD, which an MpiSession made on this thread has initialised.
  MpiTaskRunner();
  void run(const SharedTasks& tasks) const override;

 private:
  std::thread::id owner_;
  int rank_ = 0, size_ = 1;
  mutable bool busy_ = false;  ///< a set is being run (read and written by the owner thread only)
};

}  // namespace hydroid
