include(GoogleTest)

# hydroid_test(NAME SOURCES... [HEADER_ONLY] [LIBS ...] [LABELS ...]): one GoogleTest executable, its
# tests discovered into ctest. Linked with hydroid_ident and the testing library (tests/testing);
# HYDROID_SOURCE_DIR and HYDROID_BINARY are passed as compile definitions. HEADER_ONLY (the
# component tests, tests/models): linked with the header-only hydroid_models alone (and Ceres for
# ceres::Jet), so they build and run without hydroid::ident.
function(hydroid_test name)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE HYDROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_HEADER_ONLY)
    target_link_libraries(${name} PRIVATE hydroid_models Ceres::ceres)
  else()
    target_link_libraries(${name} PRIVATE hydroid_ident hydroid_testing)
    target_compile_definitions(${name} PRIVATE HYDROID_BINARY="$<TARGET_FILE:hydroid>")
    add_dependencies(${name} hydroid)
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
