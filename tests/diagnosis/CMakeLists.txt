# tests/diagnosis extras: the mismatch subset reads recordings of the reference simulators.
target_link_libraries(diagnosis_mismatch_subset_test PRIVATE hydroid_reference_cases)
