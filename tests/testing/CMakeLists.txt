# hydroid_testing: synthetic experiments and diagnosis cases made by the reference integrator, shared
# by the tests and the benchmarks (bench/). Needs hydroid::ident, not GoogleTest, so a build with
# benchmarks and without tests has it too (added from the top-level CMakeLists.txt).
add_library(hydroid_testing STATIC synthetic_case.cc fit_data.cc)
target_include_directories(hydroid_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hydroid_testing PUBLIC hydroid_ident)
