# One harness per input reader (fuzz/NAME_fuzz.cc defines LLVMFuzzerTestOneInput), built two ways:
#  - HYDROID_BUILD_FUZZERS (clang only; scripts/fuzz): fuzz_NAME, linked with libFuzzer's main; the
#    libraries it links are instrumented by the top-level CMakeLists.txt
#    (-fsanitize=fuzzer-no-link,address,undefined).
#  - HYDROID_BUILD_FUZZ_REPLAY (any compiler; scripts/sanitize): replay_NAME, the same harness with
#    replay_main.cc, which runs it once on every file named on the command line, so a corpus is
#    replayed under gcc's sanitizers too.
set(HYDROID_FUZZ_HARNESSES csv_reader sidecar mat_reader parameter_file fit_config generate_spec frf_file)
if(HYDROID_BUILD_FUZZERS)
  add_custom_target(fuzzers)
  foreach(harness ${HYDROID_FUZZ_HARNESSES})
    add_executable(fuzz_${harness} ${harness}_fuzz.cc)
    target_link_libraries(fuzz_${harness} PRIVATE hydroid_ident)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
    add_dependencies(fuzzers fuzz_${harness})
  endforeach()
  # The .mat harness's seeds, written with libmatio (the repository holds no .mat file).
  add_executable(fuzz_mat_seeds mat_seeds.cc)
  target_link_libraries(fuzz_mat_seeds PRIVATE PkgConfig::MATIO)
  target_link_options(fuzz_mat_seeds PRIVATE -fsanitize=address,undefined)
  add_dependencies(fuzzers fuzz_mat_seeds)
else()
  add_custom_target(fuzz_replays)
  foreach(harness ${HYDROID_FUZZ_HARNESSES})
    add_executable(replay_${harness} ${harness}_fuzz.cc replay_main.cc)
    target_link_libraries(replay_${harness} PRIVATE hydroid_ident)
    add_dependencies(fuzz_replays replay_${harness})
  endforeach()
endif()
