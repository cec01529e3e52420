include(${PROJECT_SOURCE_DIR}/cmake/embed_builtin.cmake)
set(builtin_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp)
set(thesis_table ${PROJECT_SOURCE_DIR}/data/thesis_table_b1.txt)
set(igrf14_table ${PROJECT_SOURCE_DIR}/data/igrf14coeffs.txt)
set(wmm_json ${MAGADCS_GEOMAGNETISM_DIR}/data/wmm-2025.json)
magadcs_embed_builtin(${builtin_cpp} ${thesis_table} ${igrf14_table} ${wmm_json})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${thesis_table} ${igrf14_table} ${wmm_json})

configure_file(${PROJECT_SOURCE_DIR}/include/magadcs/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/magadcs/version.hpp @ONLY)

add_library(magadcs
  time/epoch.cpp
  field/model.cpp
  field/geodesy.cpp
  field/loaders.cpp
  field/dipole.cpp
  field/accuracy.cpp
  orbit/elements.cpp
  orbit/kepler.cpp
  orbit/propagator.cpp
  orbit/orbital_frame.cpp
  orbit/earth_rotation.cpp
  orbit/tle.cpp
  orbit/sgp4.cpp
  orbit/teme.cpp
  attitude/quaternion.cpp
  attitude/dynamics.cpp
  attitude/equilibrium.cpp
  env/sun.cpp
  env/shadow.cpp
  env/atmosphere.cpp
  env/surface.cpp
  control/actuation.cpp
  control/controller.cpp
  control/magnetometer.cpp
  control/torquer_drive.cpp
  control/bdot.cpp
  control/modes.cpp
  control/pd.cpp
  design/riccati.cpp
  design/periodic_riccati.cpp
  design/linear_model.cpp
  control/lqr.cpp
  control/periodic_lqr.cpp
  design/design.cpp
  design/floquet.cpp
  design/optimize.cpp
  design/robustness.cpp
  design/tune.cpp
  design/detumble.cpp
  hardware/coil.cpp
  hardware/analysis.cpp
  sim/simulator.cpp
  io/scenario.cpp
  reproduce/thesis.cpp
  io/results.cpp
  ${builtin_cpp})
target_include_directories(magadcs
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/field)
# SLICOT (SB02OD, Riccati) is a static Fortran library: it needs LAPACK, BLAS and the Fortran runtime.
find_library(MAGADCS_SLICOT_LIB NAMES slicot REQUIRED)
find_package(LAPACK REQUIRED)
find_library(MAGADCS_GFORTRAN_LIB NAMES gfortran libgfortran.so.5 REQUIRED
             HINTS /usr/lib/gcc/x86_64-linux-gnu/12 /usr/lib/x86_64-linux-gnu)
# NLopt's C++ API (Debian libnlopt-cxx-dev); its CMake package name clashes with the C library's.
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx)
target_link_libraries(magadcs PUBLIC Eigen3::Eigen magadcs_options
  PRIVATE PkgConfig::ERFA yaml-cpp Boost::headers nlohmann_json::nlohmann_json
          PkgConfig::NLOPT_CXX ${MAGADCS_SLICOT_LIB} ${LAPACK_LIBRARIES} ${MAGADCS_GFORTRAN_LIB})
# -fno-math-errno: the library never reads errno, and with it set every std::sqrt carries a
# compare and a branch to the libm call that would set it (the simulator's hot path has eight).
target_compile_options(magadcs PRIVATE -fopenmp-simd -fno-math-errno)
# where `magadcs run` finds the report script (tools/report/make_report.py)
target_compile_definitions(magadcs PRIVATE MAGADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
