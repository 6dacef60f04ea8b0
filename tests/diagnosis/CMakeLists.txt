# tests/diagnosis extras: the mismatch subset reads recordings of the reference simulators.
target_link_libraries(diagnosis_mismatch_subset_test PRIVATE hydroid_reference_cases)
# The MPI test runs `mpirun -n 2/3 hydroid diagnose` when hydroid is built with MPI.
if(HYDROID_WITH_MPI)
  target_compile_definitions(diagnosis_mpi_diagnose_test PRIVATE HYDROID_WITH_MPI=1 MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
