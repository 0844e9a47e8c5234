cmake_minimum_required(VERSION 3.25)
project(cdem VERSION 0.1.0 DESCRIPTION "Cohesive-beam DEM for crack initiation in heterogeneous brittle media"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CDEM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(CDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDEM_CHECK_STATE "Whole-state checks during runs by default (core/state_check.hpp)" OFF)
option(CDEM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

# --- Dependencies: Debian 12 packages only (scripts/setup-debian.sh installs them) -------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED CONFIG COMPONENTS random)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(xtensor REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI COMPONENTS CXX)
option(CDEM_WITH_MPI "Distribute studies over MPI ranks" ${MPI_FOUND})
if(CDEM_WITH_MPI AND NOT MPI_FOUND)
  message(FATAL_ERROR "CDEM_WITH_MPI=ON but no MPI was found (install libopenmpi-dev)")
endif()

# --- Flags every target shares ----------------------------------------------------------------
# -ffp-contract=off: FMA contraction is the one value-changing transform compilers apply by
# default; without it results would depend on the target's instruction set (ARCHITECTURE.md).
add_library(cdem_flags INTERFACE)
target_compile_options(cdem_flags INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off -Wall -Wextra -Wpedantic>)
if(CDEM_SANITIZE)
  target_compile_options(cdem_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
  target_link_options(cdem_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(studies)
add_subdirectory(stats)
add_subdirectory(app)

if(CDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(CDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
if(CDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
