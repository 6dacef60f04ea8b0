#pragma once
// `mpirun -n N hydroid batch MANIFEST.json`: the items of a batch distributed over MPI ranks (Open
// MPI's C API). Rank 0 coordinates: it hands out one item index at a time to whichever rank asks
// (dynamic scheduling, so a long item does not stall the rest), collects each outcome, prints the
// progress and, after the last item, writes the summary. Ranks 1..N-1 run the items in-process
// (ident/batch/batch_item.h), one at a time, on a thread beside the one making the MPI calls. An
// item's files depend only on the item, so they are the same as the single-process run's whatever
// N and the order the items finish in.
//
// Faults (Open MPI without ULFM reports no dead rank, so hydroid watches for itself): every worker
// sends rank 0 a heartbeat every second (ten per timeout when the timeout is shorter) while it runs
// an item or waits for one; rank 0 gives up a worker silent for longer than the timeout, retries
// its item once on another rank and goes on without it (ident/batch/item_dispatch.h has the rules).
// Rank 0 sends heartbeats to the waiting workers, which end with an error when it falls silent.
// A rank's death ends the whole job unless mpirun runs with --enable-recovery.
//
// Built only with the CMake option HYDROID_WITH_MPI (on by default when MPI is found); MPI lives in
// the executable, never in hydroid::ident, so the installed library does not depend on it.

#include <optional>
#include <vector>

#include "apps/mpi_session.h"
#include "ident/batch/batch_run.h"

namespace hydroid {

/// Whether the launcher reports exit code 0 whatever the ranks return: Open MPI 4.1's mpirun with
/// --enable-recovery (its environment has OMPI_MCA_orte_enable_recovery=1; measured: rank 0's
/// exit code 3, and even MPI_Abort's, give mpirun's 0).
bool exit_code_hidden_by_launcher();

/// Runs the items over the ranks (MPI_Init_thread and MPI_Finalize inside). Rank 0 returns the
/// outcomes in item order; the other ranks return nullopt once rank 0 has no more work. A worker
/// is given up after `rank_timeout` seconds (> 0) without a message from it; a worker throws
/// ends the job (MPI_Abort) when rank 0 has been silent that long.
std::optional<std::vector<batch::ItemOutcome>> run_items_over_mpi(const batch::BatchManifest& manifest,
                                                                  const fit::FitConfig& base,
                                                                  const batch::BatchRunOptions& options,
                                                                  double rank_timeout);

}  // namespace hydroid
