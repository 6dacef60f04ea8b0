# The MPI test runs `mpirun -n 2/3 hydroid fit` (a multistart) when hydroid is built with MPI.
if(HYDROID_WITH_MPI)
  target_compile_definitions(fit_mpi_multistart_test PRIVATE HYDROID_WITH_MPI=1 MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
