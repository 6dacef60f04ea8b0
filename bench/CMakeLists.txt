# Benchmarks (Google Benchmark). Each bench/*.cc becomes one executable bench_<name>, built by
# `cmake --build build --target benchmarks`, not by the default target: they are run by hand on an
# idle machine, and bench_system_fit alone is ~3 min of compilation the test suite does not need.
file(GLOB HYDROID_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_custom_target(benchmarks)
foreach(src ${HYDROID_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} EXCLUDE_FROM_ALL ${src})
  add_dependencies(benchmarks bench_${name})
  target_link_libraries(bench_${name} PRIVATE hydroid_ident hydroid_testing benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE HYDROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
