include(GoogleTest)

# The test executables' own sources are compiled at HYDROID_TEST_OPTIMIZATION (default -O1: test
# bodies are many and run briefly, and -O1 compiles them in ~70 % of -O3's time); the libraries
# they test (hydroid_ident, hydroid_testing, the reference simulators) keep the build type's flags.
# The header-only model tests compile the component headers at this level too.
set(HYDROID_TEST_OPTIMIZATION "-O1" CACHE STRING "Optimisation flags of the test executables' own sources")

# Compile and link settings of one test executable (or of the host of the tests' precompiled
# headers, which must match them): GoogleTest, HYDROID_SOURCE_DIR, and either hydroid_ident with
# the testing library and HYDROID_BINARY, or (header_only) the header-only hydroid_models.
function(hydroid_test_settings target header_only)
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE HYDROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE ${HYDROID_TEST_OPTIMIZATION})
  if(header_only)
    target_link_libraries(${target} PRIVATE hydroid_models Ceres::ceres)
  else()
    target_link_libraries(${target} PRIVATE hydroid_ident hydroid_testing)
    target_compile_definitions(${target} PRIVATE HYDROID_BINARY="$<TARGET_FILE:hydroid>")
  endif()
endfunction()

# Two hosts precompile GoogleTest, Ceres, Eigen and nlohmann-json once for all tests (one per
# kind of settings); every test reuses its kind's.
if(HYDROID_PRECOMPILED_HEADERS)
  foreach(kind library header_only)
    hydroid_precompiled_headers_host(hydroid_test_headers_${kind} <gtest/gtest.h> <gmock/gmock.h>)
    if(kind STREQUAL "header_only")
      hydroid_test_settings(hydroid_test_headers_${kind} TRUE)
    else()
      hydroid_test_settings(hydroid_test_headers_${kind} FALSE)
    endif()
  endforeach()
endif()

# hydroid_test(NAME SOURCES... [HEADER_ONLY] [LIBS ...] [LABELS ...]): one GoogleTest executable, its
# tests discovered into ctest. Linked with hydroid_ident and the testing library (tests/testing);
# HYDROID_SOURCE_DIR and HYDROID_BINARY are passed as compile definitions. HEADER_ONLY (the
# component tests, tests/models): linked with the header-only hydroid_models alone (and Ceres for
# ceres::Jet), so they build and run without hydroid::ident.
function(hydroid_test name)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  if(ARG_HEADER_ONLY)
    hydroid_test_settings(${name} TRUE)
    set(kind header_only)
  else()
    hydroid_test_settings(${name} FALSE)
    add_dependencies(${name} hydroid)
    set(kind library)
  endif()
  if(HYDROID_PRECOMPILED_HEADERS)
    target_precompile_headers(${name} REUSE_FROM hydroid_test_headers_${kind})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Each area folder (tests/data, tests/models, ...): every AREA/NAME_test.cc is one executable
# AREA_NAME labelled AREA; an AREA/CMakeLists.txt, where present, adds what a glob cannot
# (extra libraries, non-GoogleTest checks). tests/testing is the testing library, added from the
# top-level CMakeLists.txt.
file(GLOB HYDROID_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${HYDROID_TEST_AREAS})
  if(IS_DIRECTORY ${area_dir})
    get_filename_component(area ${area_dir} NAME)
    file(GLOB area_tests CONFIGURE_DEPENDS ${area_dir}/*_test.cc)
    set(header_only "")
    if(area STREQUAL "models")
      set(header_only HEADER_ONLY)
    endif()
    foreach(src ${area_tests})
      get_filename_component(name ${src} NAME_WE)
      hydroid_test(${area}_${name} ${src} ${header_only} LABELS ${area})
    endforeach()
    if(EXISTS ${area_dir}/CMakeLists.txt AND NOT area STREQUAL "testing")
      add_subdirectory(${area_dir})
    endif()
  endif()
endforeach()
