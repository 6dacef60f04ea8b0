# The MPI tests run `mpirun -n 2/3 hydroid batch` when hydroid is built with MPI.
if(HYDROID_WITH_MPI)
  foreach(test batch_mpi_batch_test batch_mpi_fault_test)
    target_compile_definitions(${test} PRIVATE HYDROID_WITH_MPI=1 MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endforeach()
endif()
