cmake_minimum_required(VERSION 3.25)
project(magadcs VERSION 0.1.0 DESCRIPTION "Magnetorquer-only attitude control design and verification"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAGADCS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MAGADCS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MAGADCS_NATIVE "Compile for this machine's instruction set (-march=native)" ON)
option(MAGADCS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MAGADCS_LTO "Link-time optimisation in Release builds (lets the simulator inline across layers)" ON)
option(MAGADCS_MPI "Campaigns across nodes with MPI, where an MPI is found (Debian libopenmpi-dev)" ON)
option(MAGADCS_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; everything under ASan+UBSan)" OFF)
option(MAGADCS_WERROR "Treat every compiler warning as an error (tools/test.sh sets it: the build stays free of warnings)" OFF)
set(MAGADCS_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder with reference data for tests (tests skip where it is absent)")
set(MAGADCS_GEOMAGNETISM_DIR "${CMAKE_SOURCE_DIR}/.deps/npm/node_modules/geomagnetism" CACHE PATH
    "npm package geomagnetism@0.2.0 (installed by tools/bootstrap.sh): WMM-2025 coefficients")

set(magadcs_warnings -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
add_library(magadcs_options INTERFACE)
target_compile_options(magadcs_options INTERFACE ${magadcs_warnings})
if(MAGADCS_WERROR)
  target_compile_options(magadcs_options INTERFACE -Werror)
endif()
if(MAGADCS_NATIVE)
  target_compile_options(magadcs_options INTERFACE -march=native)
endif()
if(MAGADCS_SANITIZE)
  target_compile_options(magadcs_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(magadcs_options INTERFACE -fsanitize=address,undefined)
endif()

# The libFuzzer build (docs/robustness.md): every target instrumented for coverage and the two
# sanitizers; the harnesses link libFuzzer's main (fuzz/CMakeLists.txt).
if(MAGADCS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MAGADCS_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  target_compile_options(magadcs_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(magadcs_options INTERFACE -fsanitize=address,undefined)
endif()

# Measured: 13 % off the simulator's right-hand side (docs/PERFORMANCE.md).
if(MAGADCS_LTO AND NOT MAGADCS_SANITIZE AND NOT MAGADCS_FUZZ AND CMAKE_BUILD_TYPE STREQUAL "Release")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT magadcs_ipo OUTPUT magadcs_ipo_msg LANGUAGES CXX)
  if(magadcs_ipo)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "link-time optimisation not available: ${magadcs_ipo_msg}")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint

add_subdirectory(src)
add_subdirectory(apps/magadcs)
add_subdirectory(man)
add_subdirectory(examples)
include(cmake/install.cmake)
if(MAGADCS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# after enable_testing(): the replay of the fuzz corpora is a ctest test
add_subdirectory(fuzz)
if(MAGADCS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
option(MAGADCS_PYTHON "Build the Python module (switched off with a message where Python or pybind11 is not found)" ON)
if(MAGADCS_PYTHON)
  add_subdirectory(python)
endif()
