include(${PROJECT_SOURCE_DIR}/cmake/embed_builtin.cmake)
set(builtin_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp)
set(thesis_table ${PROJECT_SOURCE_DIR}/data/thesis_table_b1.txt)
set(igrf14_table ${PROJECT_SOURCE_DIR}/data/igrf14coeffs.txt)
set(wmm_json ${MAGADCS_GEOMAGNETISM_DIR}/data/wmm-2025.json)
magadcs_embed_builtin(${builtin_cpp} ${thesis_table} ${igrf14_table} ${wmm_json})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${thesis_table} ${igrf14_table} ${wmm_json})
# the report script, compiled in: `magadcs run` writes it into its working folder and runs it, so an
# installed magadcs reads nothing from the source tree
include(${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
set(report_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_script.cpp)
magadcs_embed_text(${report_cpp} kMakeReportPy ${PROJECT_SOURCE_DIR}/tools/report/make_report.py)
# and the campaign's (io::write_campaign_report, tools/report/campaign_report.py), the same way
set(campaign_report_cpp ${CMAKE_CURRENT_BINARY_DIR}/campaign_report_script.cpp)
magadcs_embed_text(${campaign_report_cpp} kCampaignReportPy ${PROJECT_SOURCE_DIR}/tools/report/campaign_report.py)

configure_file(${PROJECT_SOURCE_DIR}/include/magadcs/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/magadcs/version.hpp @ONLY)

add_library(magadcs
  random.cpp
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
  control/sensor_noise.cpp
  control/magnetometer.cpp
  control/gyro.cpp
  control/sun_sensors.cpp
  control/vector_camera.cpp
  control/torquer_drive.cpp
  control/bdot.cpp
  control/modes.cpp
  control/pd.cpp
  control/pid.cpp
  control/attitude_estimator.cpp
  control/flight_computer.cpp
  control/dipole_estimator.cpp
  determination/wahba.cpp
  determination/mekf.cpp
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
  design/capture.cpp
  design/scenario_optimize.cpp
  design/dispersion.cpp
  design/campaign_stats.cpp
  hardware/coil.cpp
  hardware/analysis.cpp
  sim/simulator.cpp
  sim/attitude_sensors.cpp
  sim/rules.cpp
  io/scenario.cpp
  io/scenario_environment.cpp
  io/scenario_hardware.cpp
  io/scenario_laws.cpp
  assemble/assemble.cpp
  reproduce/thesis.cpp
  io/results.cpp
  io/design_json.cpp
  io/campaign_json.cpp
  io/campaign_report.cpp
  io/dispersions.cpp
  campaign/campaign.cpp
  campaign/database.cpp
  campaign/mpi.cpp
  ${builtin_cpp}
  ${report_cpp}
  ${campaign_report_cpp})
target_include_directories(magadcs
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/field)
# SLICOT (SB02OD, Riccati) is a static Fortran library: it needs LAPACK, BLAS and the Fortran runtime.
find_library(MAGADCS_SLICOT_LIB NAMES slicot REQUIRED)
find_package(LAPACK REQUIRED)
find_library(MAGADCS_GFORTRAN_LIB NAMES gfortran libgfortran.so.5 REQUIRED
             HINTS /usr/lib/gcc/x86_64-linux-gnu/12 /usr/lib/x86_64-linux-gnu)
# NLopt's C++ API (Debian libnlopt-cxx-dev); its CMake package name clashes with the C library's.
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx)
# SQLite 3 for the campaigns' results database (Debian libsqlite3-dev; FindSQLite3, CMake >= 3.14).
find_package(SQLite3 REQUIRED)
# The build's warnings, -march and sanitizers reach what links magadcs in this tree only; an
# installed magadcs carries what its users' code must share (cmake/install.cmake). The
# header-only dependencies are not needed by users of the static library.
target_link_libraries(magadcs PUBLIC Eigen3::Eigen $<BUILD_INTERFACE:magadcs_options>
  PRIVATE PkgConfig::ERFA yaml-cpp $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          PkgConfig::NLOPT_CXX SQLite::SQLite3 ${MAGADCS_SLICOT_LIB} ${LAPACK_LIBRARIES} ${MAGADCS_GFORTRAN_LIB})
# MPI for campaigns across nodes (Debian libopenmpi-dev; campaign/mpi.hpp): optional, and off
# under the sanitizers (Open MPI's own allocations would be reported as leaks).
set(MAGADCS_HAVE_MPI OFF)
if(MAGADCS_MPI AND NOT MAGADCS_SANITIZE AND NOT MAGADCS_FUZZ)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(MAGADCS_HAVE_MPI ON)
    target_link_libraries(magadcs PRIVATE MPI::MPI_CXX)
    set_source_files_properties(campaign/mpi.cpp PROPERTIES COMPILE_DEFINITIONS MAGADCS_HAVE_MPI)
  else()
    message(STATUS "MPI not found (Debian libopenmpi-dev): campaigns run on one machine only")
  endif()
endif()
set(MAGADCS_HAVE_MPI ${MAGADCS_HAVE_MPI} PARENT_SCOPE)
# -fno-math-errno: the library never reads errno, and with it set every std::sqrt carries a
# compare and a branch to the libm call that would set it (the simulator's hot path has eight).
target_compile_options(magadcs PRIVATE -fopenmp-simd -fno-math-errno)
# The campaign statistics reproduce numpy's histogram edges and percentiles to the bit (a value
# on an edge falls in the bin numpy puts it in): no fused multiply-adds, which -march=native
# would otherwise let the compiler form from first + i * step.
set_source_files_properties(design/campaign_stats.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
