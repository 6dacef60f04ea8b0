#pragma once
// The processes one `hydroid diagnose` or `hydroid fit` runs on: under an MPI launcher with more
// than one rank (a build with HYDROID_WITH_MPI), an MPI session and the task runner that spreads
// the command's independent tasks over the ranks (apps/mpi_task_runner.h); otherwise this process
// alone. Every rank runs the whole command; one of them prints and writes.

#include <memory>

#include "ident/core/task_runner.h"

namespace hydroid {

class CommandRanks {
 public:
  /// Starts MPI when launched with several ranks (MPI_Finalize in the destructor).
  CommandRanks();
  ~CommandRanks();
  CommandRanks(const CommandRanks&) = delete;
  CommandRanks& operator=(const CommandRanks&) = delete;

  /// Null in a single process: the command's own threads.
  const TaskRunner* task_runner() const;
  /// Whether this process prints and writes the outputs (rank 0, or the single process).
  bool writes() const;

 private:
  struct Mpi;
  std::unique_ptr<Mpi> mpi_;
};

}  // namespace hydroid
