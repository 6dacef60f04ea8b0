# tests/diagnosis_long extras: the mismatch matrix reads recordings of the reference simulators.
target_link_libraries(diagnosis_long_mismatch_matrix_test PRIVATE hydroid_reference_cases)
