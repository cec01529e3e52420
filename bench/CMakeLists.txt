# Google Benchmark programs. bench_field times magadcs's field synthesis against GeographicLib's
# MagneticModel on identical coefficients (docs/PERFORMANCE.md); run it with run_field_bench.sh.
#
# Both dependencies are optional for the rest of the project: without them this directory only
# warns and builds nothing.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(WARNING "Google Benchmark not found (Debian: libbenchmark-dev); bench/ is not built")
  return()
endif()

# GeographicLib: a CMake package config where one is installed (target GeographicLib::GeographicLib);
# Debian's libgeographiclib-dev ships only the find module FindGeographicLib.cmake in
# /usr/share/cmake/geographiclib, which sets GeographicLib_LIBRARIES and GeographicLib_INCLUDE_DIRS
# and defines no target, so one is made here.
find_package(GeographicLib CONFIG QUIET)
if(NOT TARGET GeographicLib::GeographicLib)
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
  find_package(GeographicLib MODULE QUIET)
  if(GeographicLib_FOUND)
    add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
    set_target_properties(GeographicLib::GeographicLib PROPERTIES
      INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}"
      INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
  endif()
endif()
if(NOT TARGET GeographicLib::GeographicLib)
  message(WARNING "GeographicLib not found (Debian: libgeographiclib-dev); bench_field is not built")
  return()
endif()

add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE magadcs magadcs_options GeographicLib::GeographicLib
                      benchmark::benchmark)
target_compile_definitions(bench_field PRIVATE MAGADCS_SHARED_DIR="${MAGADCS_SHARED_DIR}")

# The simulator beside scipy_sim.py and octave_sim.m (shared/peers); run_sim_bench.sh prints ratios.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE magadcs magadcs_options benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE MAGADCS_SHARED_DIR="${MAGADCS_SHARED_DIR}" MAGADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Floquet check and the Nelder-Mead Q optimisation beside peers/floquet_scipy.py;
# run_control_bench.sh prints the ratios.
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE magadcs magadcs_options benchmark::benchmark)
target_compile_definitions(bench_control PRIVATE MAGADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A campaign's throughput: bare simulations against the same runs through the pool and the
# database (docs/PERFORMANCE.md, "Campaigns").
add_executable(bench_campaign bench_campaign.cpp)
target_link_libraries(bench_campaign PRIVATE magadcs magadcs_options benchmark::benchmark)
target_compile_definitions(bench_campaign PRIVATE MAGADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
