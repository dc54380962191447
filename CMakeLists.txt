cmake_minimum_required(VERSION 3.22)
project(jcsweep VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JCSWEEP_BUILD_TESTS "Build the test suite" ON)
option(JCSWEEP_BUILD_BENCHMARKS "Build the benchmark target (tests/bench)" ON)
option(JCSWEEP_BUILD_FUZZERS "Build the libFuzzer targets (tests/fuzz); Clang only" OFF)
option(JCSWEEP_CCACHE "Compile through ccache when it is installed" ON)

# ccache (Debian's `ccache`) makes a rebuild of unchanged files, in any build
# directory of this machine, a cache lookup; a launcher named by the user wins.
if(JCSWEEP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(JCSWEEP_CCACHE_PROGRAM ccache)
  if(JCSWEEP_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${JCSWEEP_CCACHE_PROGRAM}")
  endif()
endif()

# The tsan preset names a ThreadSanitizer-instrumented oneTBB
# (third_party_notes/onetbb-tsan.md); never fall back to the system one there.
# First of the packages: Ceres' FindSuiteSparse looks for TBB too, and the
# first lookup defines TBB::tbb for the whole build.
set(JCSWEEP_TBB_DIR "" CACHE PATH "Use only the oneTBB whose TBBConfig.cmake is in this directory")
if(JCSWEEP_TBB_DIR)
  if(NOT EXISTS "${JCSWEEP_TBB_DIR}/TBBConfig.cmake")
    message(FATAL_ERROR "No TBBConfig.cmake in JCSWEEP_TBB_DIR=${JCSWEEP_TBB_DIR}; "
      "for the tsan preset run third_party_notes/build-tbb-tsan.sh first")
  endif()
  set(TBB_DIR "${JCSWEEP_TBB_DIR}" CACHE PATH "" FORCE)
  find_package(TBB REQUIRED CONFIG NO_DEFAULT_PATH)
else()
  find_package(TBB REQUIRED)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
include(cmake/TomlPlusPlus.cmake)  # header-only, with an upstream fix (see there)

add_compile_options(-Wall -Wextra -Wpedantic)

if(JCSWEEP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR
      "JCSWEEP_BUILD_FUZZERS=ON needs Clang (libFuzzer is part of Clang), but the C++ compiler "
      "is ${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build directory "
      "with `cmake --preset fuzz` or -DCMAKE_CXX_COMPILER=clang++.")
  endif()
  # Every library the fuzz targets link gets libFuzzer's coverage
  # instrumentation and the sanitizers; only the fuzz executables link the
  # libFuzzer runtime (-fsanitize=fuzzer, in tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # toml++'s assertions on, so that the fuzzers check the TOML parser too.
  include(tests/fuzz/toml_for_fuzzing.cmake)
endif()

include(cmake/JcsweepHelpers.cmake)

if(JCSWEEP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

add_subdirectory(src)
if(JCSWEEP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# Benchmarks are a target of their own, never timed tests.
if(JCSWEEP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()
if(JCSWEEP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
