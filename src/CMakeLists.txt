include(${PROJECT_SOURCE_DIR}/cmake/embed_builtin.cmake)
set(builtin_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp)
set(thesis_table ${PROJECT_SOURCE_DIR}/data/thesis_table_b1.txt)
set(wmm_json ${MAGADCS_GEOMAGNETISM_DIR}/data/wmm-2025.json)
magadcs_embed_builtin(${builtin_cpp} ${thesis_table} ${wmm_json})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${thesis_table} ${wmm_json})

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
  attitude/quaternion.cpp
  attitude/dynamics.cpp
  control/actuation.cpp
  control/pd.cpp
  sim/simulator.cpp
  io/scenario.cpp
  io/results.cpp
  ${builtin_cpp})
target_include_directories(magadcs
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/field)
target_link_libraries(magadcs PUBLIC Eigen3::Eigen magadcs_options PRIVATE PkgConfig::ERFA yaml-cpp Boost::headers nlohmann_json::nlohmann_json)
target_compile_options(magadcs PRIVATE -fopenmp-simd)
