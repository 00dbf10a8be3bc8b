# softgrain: 2D DEM-EFG simulator for soft-rigid granular mixtures.
cmake_minimum_required(VERSION 3.22)
project(softgrain VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SOFTGRAIN_BUILD_TESTS "Build the test suite" ON)
option(SOFTGRAIN_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(SOFTGRAIN_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; tests/fuzz/run.sh)" OFF)
option(SOFTGRAIN_PCH "Precompile the heavy third-party headers per target (OFF: check that each file includes what it uses)" ON)

# Eigen/Core is parsed by 124 of the 149 files, toml++ by 43, GoogleTest by
# every test file; precompiled once per library and test target, the clean
# build's compile time falls from 574 to 491 CPU s (4 min 58 -> 4 min 20 on
# 2 cores; docs/performance.md, "make test time"). Not for apps/: CLI11 and
# OpenCV there cost code generation more than parsing, and its build was
# slower with them precompiled (134 -> 157 CPU s). Not for meshfree/: its
# soft_kernel.cpp is built with -ffp-contract=off, and with a precompiled
# header GCC 12 built the target_clones (avx512f, avx2) of its batch kernel
# without it (66 FMAs where there were none), so the batch no longer matched
# the lone body bit for bit (SoftKernel.BatchEqualsSingleBodiesBitForBit).
# A file with its own compile options must not take a target's PCH.
function(softgrain_pch target)
  if(SOFTGRAIN_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# All dependencies are Debian packages (see Makefile: deps).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# SuiteSparse 5.x on Debian ships no CMake package: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD INTERFACE IMPORTED)
target_include_directories(SuiteSparse::CHOLMOD INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(SuiteSparse::CHOLMOD INTERFACE ${CHOLMOD_LIBRARY})

add_library(softgrain_warnings INTERFACE)
target_compile_options(softgrain_warnings INTERFACE -Wall -Wextra -Wpedantic)
# CGAL warns loudly with -Wpedantic in its own headers; they are system headers.

add_subdirectory(geometry)
add_subdirectory(contact)
add_subdirectory(meshfree)
add_subdirectory(core)
add_subdirectory(apps)

if(SOFTGRAIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SOFTGRAIN_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
