cmake_minimum_required(VERSION 3.25)
project(pips VERSION 0.1.0 LANGUAGES CXX)

# Release unless asked otherwise: pips is measured, a debug build would mislead.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PIPS_NATIVE "Compile for the building machine's ISA (-march=native)" ON)
set(PIPS_MARCH "x86-64-v3" CACHE STRING "-march value used when PIPS_NATIVE is OFF (x86-64-v3 = AVX2+FMA, 8 lanes)")
option(PIPS_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PIPS_PROFILE "Debug symbols and frame pointers for perf (scripts/profile)" OFF)
option(PIPS_BUILD_TESTS "Build pips_tests" ON)
option(PIPS_BUILD_BENCH "Build pips_bench" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Flags every pips target shares, carried by the pips_simd interface target.
add_library(pips_flags INTERFACE)
# No contraction of a * b + c into fma behind our back: scalar oracles and packet kernels must
# round alike, so fused multiply-adds are written out (pips::fma) where they are wanted.
# Warnings, -O3 and fp-contract are pips's own: an installed pips (cmake/install.cmake) passes
# on only the ISA, which fixes the packet width W that its headers and libraries agree on.
target_compile_options(pips_flags INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wno-psabi -ffp-contract=off $<$<CONFIG:Release>:-O3>>)
set_target_properties(pips_flags PROPERTIES EXPORT_NAME flags)
if(PIPS_NATIVE)
  target_compile_options(pips_flags INTERFACE -march=native)
else()
  target_compile_options(pips_flags INTERFACE -march=${PIPS_MARCH})
endif()
if(PIPS_PROFILE)
  target_compile_options(pips_flags INTERFACE -g -fno-omit-frame-pointer)
endif()
if(PIPS_SANITIZE)
  target_compile_options(pips_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(pips_flags INTERFACE -fsanitize=address,undefined)
endif()

find_package(xsimd 8.1 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR 3.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED) # 2.0.0rc10 in Debian 12; its version "2rc10" compares badly
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Embree is only the baseline of the kernel benchmarks; without it pips builds all the same.
find_package(embree 3 QUIET)
# MPI (Open MPI): pips render and pips animate across ranks (core/mpi/). On by default when an
# MPI is installed; without it, or with -DPIPS_MPI=OFF, pips is the single-machine build.
find_package(MPI COMPONENTS CXX QUIET)
option(PIPS_MPI "Render across MPI ranks (needs an MPI, e.g. Debian's libopenmpi-dev)" ${MPI_CXX_FOUND})
if(PIPS_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "PIPS_MPI is ON but no MPI was found: install libopenmpi-dev or -DPIPS_MPI=OFF")
endif()
message(STATUS "pips: MPI rendering ${PIPS_MPI}")

add_subdirectory(simd)
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(cli)
# cmake --install: the pips executable, the libraries, the public headers and the CMake package
# (find_package(pips CONFIG) with pips::core and pips::scene; docs/api.md).
include(cmake/install.cmake)

# ---- fuzzing ----------------------------------------------------------------------------------
# libFuzzer targets of the .iv and .csg readers (tests/fuzz/), with AddressSanitizer and UBSan.
# clang only: configure with -DCMAKE_CXX_COMPILER=clang++ -DPIPS_FUZZ=ON (scripts/test does).
option(PIPS_FUZZ "Build the libFuzzer targets of the scene readers (clang)" OFF)
if(PIPS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PIPS_FUZZ needs clang++: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_subdirectory(tests/fuzz)
endif()

if(PIPS_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PIPS_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(bench)
endif()
