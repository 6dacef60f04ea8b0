#include "apps/command_ranks.h"

#ifdef HYDROID_WITH_MPI
#include "apps/mpi_session.h"
#include "apps/mpi_task_runner.h"
#endif

namespace hydroid {

#ifdef HYDROID_WITH_MPI
struct CommandRanks::Mpi {
  MpiSession session;  // first: the runner reads the communicator it initialises
  MpiTaskRunner runner;
};

CommandRanks::CommandRanks() {
  if (launched_with_several_ranks()) mpi_ = std::make_unique<Mpi>();
}
const TaskRunner* CommandRanks::task_runner() const { return mpi_ ? &mpi_->runner : nullptr; }
bool CommandRanks::writes() const { return !mpi_ || mpi_->session.rank() == 0; }
#else
struct CommandRanks::Mpi {};

CommandRanks::CommandRanks() = default;
const TaskRunner* CommandRanks::task_runner() const { return nullptr; }
bool CommandRanks::writes() const { return true; }
#endif

CommandRanks::~CommandRanks() = default;

}  // namespace hydroid
