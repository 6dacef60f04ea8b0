# The reference simulators (boom, actuator) written from the source documents independently of
# hydroid's systems: plain C++ and Eigen, no hydroid header (hydroid_reference). The mismatch
# cases that turn their recordings into diagnosis setups (hydroid_reference_cases) link hydroid and
# the testing library (tests/testing).
add_library(hydroid_reference STATIC
  dormand_prince.cc lookup_table.cc recorder.cc boom_reference.cc actuator_reference.cc)
target_include_directories(hydroid_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hydroid_reference PUBLIC Eigen3::Eigen)

add_library(hydroid_reference_cases STATIC mismatch_case.cc)
target_link_libraries(hydroid_reference_cases PUBLIC hydroid_reference hydroid_ident hydroid_testing GTest::gtest PRIVATE fmt::fmt)

# The tests of this folder (reference_NAME, see tests/CMakeLists.txt) test the simulators alone.
file(GLOB reference_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${reference_tests})
  get_filename_component(name ${src} NAME_WE)
  target_link_libraries(reference_${name} PRIVATE hydroid_reference)
endforeach()
