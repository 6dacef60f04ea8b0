# Installed-package tests (label `install`). Each installs this build tree into its own scratch
# prefix, then configures tests/install/consumer against it alone (find_package(hydroid),
# hydroid::ident) and
#   install_consumer: builds and runs the consumer, which writes and reads a parameter file
#                     through the installed headers and library and prints the value read;
#   install_headers:  compiles every installed header together against the installed package.
# Needs the installable targets built first (hydroid_ident, hydroid): build the default target,
# then `ctest -L install`.
foreach(mode consumer headers)
  if(mode STREQUAL "headers")
    set(all_headers ON)
    set(pass "installed headers compiled against the installed package")
  else()
    set(all_headers OFF)
    # %.17g of 40.5 is "40.5": an exact match means the double survived the write/read round trip.
    set(pass "consumer read valve\\.natural_frequency = 40\\.5 rad/s from the installed hydroid")
  endif()
  add_test(NAME install_${mode}
    COMMAND ${CMAKE_COMMAND}
      -DHYDROID_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/${mode}/prefix
      -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/${mode}/build
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DALL_HEADERS=${all_headers}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
  # PASS_REGULAR_EXPRESSION makes ctest ignore the exit code, so a failed step must also match
  # FAIL_REGULAR_EXPRESSION (the script prints "install test failed: <step>").
  set_tests_properties(install_${mode} PROPERTIES
    LABELS install
    TIMEOUT 1800
    PASS_REGULAR_EXPRESSION "${pass}"
    FAIL_REGULAR_EXPRESSION "install test failed")
endforeach()
