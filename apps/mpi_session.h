#pragma once
// MPI for the commands that spread their work over ranks under mpirun (hydroid batch, diagnose,
// fit; Open MPI's C API). Built only with HYDROID_WITH_MPI, never into hydroid::ident.

namespace hydroid {

/// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun) with more than one
/// rank: the launcher's environment says so (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_SIZE > 1).
/// Always false in a build without MPI.
bool launched_with_several_ranks();

/// MPI_Init_thread (MPI_THREAD_FUNNELED: the work may run on threads, the MPI calls stay on the
/// thread that made this session) .. MPI_Finalize. With `errors_return`, MPI calls return their
/// errors instead of ending the job (batch's fault tolerance); else an MPI error ends the job.
/// Throws RunFailure when the MPI library provides less than MPI_THREAD_FUNNELED.
class MpiSession {
 public:
  explicit MpiSession(bool errors_return = false);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace hydroid
