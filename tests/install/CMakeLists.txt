# Installed-package test: installs this build tree into a scratch prefix, then configures and
# builds tests/install/consumer against it (find_package(hydroid), hydroid::ident) and runs the
# consumer, which writes and reads a parameter file through the installed headers and library.
# Needs the installable targets built first (hydroid_ident, hydroid): `cmake --build` of the
# default target, then `ctest -L install`.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DHYDROID_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
# The consumer prints the value it read back; %.17g of 40.5 is "40.5", so an exact match here
# means the double survived the write/read round trip through the installed API.
set_tests_properties(install_consumer PROPERTIES
  LABELS install
  TIMEOUT 1800
  PASS_REGULAR_EXPRESSION "consumer read valve\\.natural_frequency = 40\\.5 rad/s from the installed hydroid"
  FAIL_REGULAR_EXPRESSION "install test failed")
