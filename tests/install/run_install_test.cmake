# cmake -P script run by the install_consumer test (see CMakeLists.txt for the variables).
# Every failing step prints "install test failed: <step>" with the step's output.

foreach(var HYDROID_BUILD_DIR PREFIX CONSUMER_SOURCE CONSUMER_BUILD CXX_COMPILER GENERATOR ALL_HEADERS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install test failed: ${var} not given")
  endif()
endforeach()

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test failed: ${name} (exit ${rc})\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# A clean prefix and consumer build each time: nothing left over from an earlier run may help.
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BUILD}")

run_step("cmake --install" ${CMAKE_COMMAND} --install "${HYDROID_BUILD_DIR}" --prefix "${PREFIX}")
file(GLOB_RECURSE config_file "${PREFIX}/*/hydroidConfig.cmake")
if(NOT config_file)
  message(FATAL_ERROR "install test failed: no hydroidConfig.cmake under ${PREFIX}")
endif()

# Only the scratch prefix: the user package registry and the system would otherwise be searched too.
run_step("configure consumer" ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE}" -B "${CONSUMER_BUILD}" -G "${GENERATOR}"
  "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DHYDROID_CONSUMER_ALL_HEADERS=${ALL_HEADERS}")

# The package found must be the one just installed, not a build tree or another installation.
file(STRINGS "${CONSUMER_BUILD}/CMakeCache.txt" found_dir REGEX "^hydroid_DIR:")
string(REGEX REPLACE "^hydroid_DIR:[A-Z]*=" "" found_dir "${found_dir}")
file(REAL_PATH "${found_dir}" found_dir)
file(REAL_PATH "${PREFIX}" real_prefix)
string(FIND "${found_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install test failed: consumer found hydroid in '${found_dir}', not under '${real_prefix}'")
endif()

if(ALL_HEADERS)
  run_step("compile every installed header" ${CMAKE_COMMAND} --build "${CONSUMER_BUILD}" --target hydroid_all_headers)
  message("installed headers compiled against the installed package")
else()
  run_step("build consumer" ${CMAKE_COMMAND} --build "${CONSUMER_BUILD}" --target hydroid_consumer)
  run_step("run consumer" "${CONSUMER_BUILD}/hydroid_consumer" "${CONSUMER_BUILD}/consumer_parameters.json")
  message("${step_output}")
endif()
