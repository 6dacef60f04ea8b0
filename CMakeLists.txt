cmake_minimum_required(VERSION 3.18)
project(hydroid VERSION 0.1.0 DESCRIPTION "Parameter identification of hydraulic systems" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HYDROID_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HYDROID_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(HYDROID_BUILD_FUZZERS "Build the libFuzzer harnesses (fuzz/, clang only; scripts/fuzz)" OFF)
option(HYDROID_PRECOMPILED_HEADERS "Precompile the Ceres, Eigen, nlohmann-json (and, for the tests, GoogleTest) headers" ON)
option(HYDROID_BUILD_FUZZ_REPLAY "Build the harnesses with a corpus-replay main (fuzz/, scripts/sanitize)" OFF)

# Every dependency is a Debian 12 package (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 content hashes in provenance
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(ZLIB REQUIRED)  # inflating compressed .mat headers to check them before libmatio does
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(Liquid REQUIRED)  # liquid-dsp: Butterworth design for derived signals and decimation
# MPI for `mpirun -n N hydroid batch` (apps/batch_over_mpi.h; the MPI C API, found through FindMPI's
# CXX component since the project enables C++ only): built when found, into the executable only, so
# the exported hydroid::ident never depends on it.
find_package(MPI COMPONENTS CXX QUIET)
option(HYDROID_WITH_MPI "hydroid batch distributes its items over MPI ranks under mpirun" ${MPI_CXX_FOUND})
if(HYDROID_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "HYDROID_WITH_MPI is ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
endif()

if(HYDROID_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HYDROID_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with -DCMAKE_CXX_COMPILER=clang++-14 (scripts/fuzz does)")
  endif()
  # Coverage and sanitizers on every library a harness links; the harnesses add libFuzzer's main
  # (fuzz/CMakeLists.txt). Eigen under ASan: see scripts/sanitize for EIGEN_MALLOC_ALREADY_ALIGNED.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# Parsing Ceres, Eigen and nlohmann-json costs ~5 s of CPU per translation unit, a third of a
# build: hydroid_ident, the hydroid executable and the tests each precompile them once
# (with ccache, set CCACHE_SLOPPINESS=pch_defines,time_macros so that such compilations are cached).
set(HYDROID_PRECOMPILED_HEADER_LIST
    <ceres/ceres.h> <Eigen/Core> <Eigen/Dense> <nlohmann/json.hpp> <fmt/format.h>
    # Boost odeint (the Rosenbrock reference, ident/simulation/rosenbrock.h) costs ~5 s of parsing
    # in each of the ~40 files that reach it.
    <boost/numeric/odeint.hpp> <boost/numeric/ublas/matrix.hpp> <boost/numeric/ublas/vector.hpp>
    <algorithm> <cmath> <functional> <map> <memory> <optional> <stdexcept> <string> <vector>)
# hydroid_precompiled_headers_host(NAME [HEADERS...]): an object library compiled from an empty
# file that precompiles the list (and HEADERS); targets reuse it (REUSE_FROM) and the caller gives it
# their compile settings. The headers live in a target of their own because the Makefile
# generator rewrites a target's flags when its sources change, which would rebuild its precompiled
# headers, and with them every object, whenever a file is added.
function(hydroid_precompiled_headers_host name)
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/precompiled_headers_host.cc
       CONTENT "// Compiled only to host precompiled headers (hydroid_precompiled_headers_host).\n")
  add_library(${name} OBJECT ${CMAKE_BINARY_DIR}/precompiled_headers_host.cc)
  target_precompile_headers(${name} PRIVATE ${HYDROID_PRECOMPILED_HEADER_LIST} ${ARGN})
endfunction()

# Warnings apply to hydroid's own sources only, not to consumers of the exported targets.
add_compile_options(-Wall -Wextra -Wpedantic)

include(GNUInstallDirs)
add_subdirectory(models)
add_subdirectory(ident)
add_subdirectory(apps)

if(HYDROID_BUILD_TESTS OR HYDROID_BUILD_BENCHMARKS)
  add_subdirectory(tests/testing)
endif()
if(HYDROID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HYDROID_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(HYDROID_BUILD_FUZZERS OR HYDROID_BUILD_FUZZ_REPLAY)
  add_subdirectory(fuzz)
endif()

# Exported CMake package: find_package(hydroid) then link hydroid::ident or hydroid::models.
include(CMakePackageConfigHelpers)
install(EXPORT hydroidTargets NAMESPACE hydroid:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hydroid)
configure_package_config_file(cmake/hydroidConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hydroidConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hydroid)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hydroidConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hydroidConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hydroidConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindLiquid.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hydroid)
