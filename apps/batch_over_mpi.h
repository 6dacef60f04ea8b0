#pragma once
// `mpirun -n N hydroid batch MANIFEST.json`: the items of a batch distributed over MPI ranks (Open
// MPI's C API). Rank 0 coordinates: it hands out one item index at a time to whichever rank asks
// (dynamic scheduling, so a long item does not stall the rest), collects each outcome, prints the
// progress and, after the last item, writes the summary. Ranks 1..N-1 run the items in-process
// (ident/batch/batch_item.h), one at a time. An item's files depend only on the item, so they are
// the same as the single-process run's whatever N and the order the items finish in.
//
// Built only with the CMake option HYDROID_WITH_MPI (on by default when MPI is found); MPI lives in
// the executable, never in hydroid::ident, so the installed library does not depend on it.

#include <optional>
#include <vector>

#include "ident/batch/batch_run.h"

namespace hydroid {

/// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun) with more than one
/// rank: the launcher's environment says so (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_SIZE > 1).
/// Always false in a build without MPI.
bool launched_with_several_ranks();

/// Runs the items over the ranks (MPI_Init and MPI_Finalize inside). Rank 0 returns the outcomes in
/// item order; the other ranks return nullopt once rank 0 has no more work.
std::optional<std::vector<batch::ItemOutcome>> run_items_over_mpi(const batch::BatchManifest& manifest,
                                                                  const fit::FitConfig& base,
                                                                  const batch::BatchRunOptions& options);

}  // namespace hydroid
