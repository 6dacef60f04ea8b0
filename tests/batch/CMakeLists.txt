# The MPI test runs `mpirun -n 2/3 hydroid batch` when hydroid is built with MPI.
if(HYDROID_WITH_MPI)
  target_compile_definitions(batch_mpi_batch_test PRIVATE HYDROID_WITH_MPI=1 MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
