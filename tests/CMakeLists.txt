include(GoogleTest)

# hydroid_test(NAME SOURCES... [LIBS ...] [LABELS ...]): one GoogleTest executable, its tests
# discovered into ctest. HYDROID_SOURCE_DIR and HYDROID_BINARY are passed as compile definitions.
function(hydroid_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE hydroid_ident GTest::gtest GTest::gmock GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    HYDROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HYDROID_BINARY="$<TARGET_FILE:hydroid>")
  add_dependencies(${name} hydroid)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Each area folder (tests/data, tests/models, ...): every AREA/NAME_test.cc is one executable
# AREA_NAME labelled AREA; an AREA/CMakeLists.txt, where present, adds what a glob cannot
# (extra libraries, non-GoogleTest checks).
file(GLOB HYDROID_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${HYDROID_TEST_AREAS})
  if(IS_DIRECTORY ${area_dir})
    get_filename_component(area ${area_dir} NAME)
    file(GLOB area_tests CONFIGURE_DEPENDS ${area_dir}/*_test.cc)
    foreach(src ${area_tests})
      get_filename_component(name ${src} NAME_WE)
      hydroid_test(${area}_${name} ${src} LABELS ${area})
    endforeach()
    if(EXISTS ${area_dir}/CMakeLists.txt)
      add_subdirectory(${area_dir})
    endif()
  endif()
endforeach()
