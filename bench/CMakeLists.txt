# Benchmarks (Google Benchmark). Each bench/*.cc becomes one executable bench_<name>.
file(GLOB HYDROID_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${HYDROID_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE hydroid_ident hydroid_testing benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE HYDROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
