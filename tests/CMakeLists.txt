find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(magadcs_tests
  time/test_epoch.cpp
  field/test_reference_values.cpp
  field/test_gmt.cpp
  field/test_model.cpp
  field/test_dipole.cpp
  field/test_loaders.cpp
  orbit/test_kepler.cpp
  sim/test_kepler_track.cpp
  orbit/test_elements.cpp
  orbit/test_propagator.cpp
  orbit/test_orbital_frame.cpp
  orbit/test_tle.cpp
  orbit/test_sgp4.cpp
  attitude/test_quaternion.cpp
  attitude/test_dynamics.cpp
  attitude/test_equilibrium.cpp
  env/test_sun.cpp
  env/test_shadow.cpp
  env/test_atmosphere.cpp
  env/test_surface.cpp
  sim/test_simulator.cpp
  sim/test_hardware_loop.cpp
  sim/test_reference_scipy.cpp
  sim/test_disturbances.cpp
  sim/test_tle_orbit.cpp
  sim/test_estimator.cpp
  sim/test_flight_computer.cpp
  sim/test_capture_examples.cpp
  sim/test_dipole_estimator.cpp
  io/test_scenario.cpp
  io/test_results.cpp
  io/test_scenario_hardware.cpp
  io/test_campaign_json.cpp
  io/test_campaign_report.cpp
  control/test_control.cpp
  control/test_capture.cpp
  control/test_pid.cpp
  control/test_riccati.cpp
  control/test_periodic_riccati.cpp
  control/test_linear_model.cpp
  control/test_full_inertia.cpp
  control/test_periodic_lqr.cpp
  control/test_tune.cpp
  control/test_floquet.cpp
  control/test_optimize.cpp
  control/test_thesis_cases.cpp
  control/test_robustness.cpp
  hardware/test_coil.cpp
  hardware/test_analysis.cpp
  control/test_gyro.cpp
  control/test_sun_sensors.cpp
  control/test_vector_camera.cpp
  determination/test_wahba.cpp
  determination/test_mekf.cpp
  design/test_dispersion.cpp
  design/test_campaign_stats.cpp
  campaign/test_campaign.cpp)
target_include_directories(magadcs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(SQLite3 REQUIRED)  # the campaign tests edit a database behind the library's back
target_link_libraries(magadcs_tests PRIVATE magadcs magadcs_options GTest::gtest_main nlohmann_json::nlohmann_json
                      SQLite::SQLite3)
target_compile_definitions(magadcs_tests PRIVATE
  MAGADCS_SHARED_DIR="${MAGADCS_SHARED_DIR}"
  MAGADCS_GEOMAGNETISM_DIR="${MAGADCS_GEOMAGNETISM_DIR}"
  MAGADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(magadcs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The configure step's SHA-256 check of the built-in IGRF-14 table (cmake/embed_builtin.cmake)
# rejects an edited copy, with a message naming the file and the hash it wants.
add_test(NAME field.embed_rejects_edited_table
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/embed_sha
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/field/embed_sha_test.cmake)
set_tests_properties(field.embed_rejects_edited_table PROPERTIES PASS_REGULAR_EXPRESSION
  "igrf14coeffs.txt: SHA-256[\n ]+[0-9a-f]+, but[\n ]+IAGA's igrf14coeffs.txt has[\n ]+8f8d88403028fc4ee92c4f38d97b46e0a87e2cfc496045b43c9e26c1d6b0903c")

# magadcs campaign through the command line (tests/campaign/campaign_cli_test.py): a campaign with
# its export and rerun, SIGKILL at five random moments and resume, SIGINT, bad input, threads.
foreach(case run_export_rerun kill_resume interrupt bad_input threads mpi report)
  add_test(NAME campaign.cli_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign/campaign_cli_test.py $<TARGET_FILE:magadcs_cli>
                   ${case} ${CMAKE_CURRENT_BINARY_DIR}/campaign_cli_${case})
  set_tests_properties(campaign.cli_${case} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
# 12 s on 2 idle cores, a minute under the sanitizers: `long`, run in the Release phase of the
# test command (as long.hokiesat_30_days)
set_tests_properties(campaign.cli_kill_resume PROPERTIES LABELS long)

add_subdirectory(cli)
add_subdirectory(man)
add_subdirectory(report)

# The long run (tests/long/long_run_test.py): 30 days of HokieSat with every disturbance, the
# history's completeness and |q|, flat memory, and a SIGKILL halfway. Label `long`: the test
# command runs it in the Release phase only (under the sanitizers it would take minutes and
# their allocator would blur the memory figure).
add_test(NAME long.hokiesat_30_days
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/long/long_run_test.py $<TARGET_FILE:magadcs_cli>
                 ${CMAKE_CURRENT_SOURCE_DIR}/long/hokiesat_30_days.yaml ${CMAKE_CURRENT_BINARY_DIR}/long_run)
set_tests_properties(long.hokiesat_30_days PROPERTIES LABELS long TIMEOUT 900)

# The installed package (tests/consumer/run_consumer_test.sh): `cmake --install` into a fresh
# prefix, a project that find_package(magadcs)s it, and the installed programs run with the
# source and build trees hidden. Not under the sanitizers: an installed archive built with
# them would need their runtime in the consumer's link.
if(NOT MAGADCS_SANITIZE AND NOT MAGADCS_FUZZ)
  add_test(NAME install.consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# The flight computer cannot see the plant (docs/architecture.md): its header and the filter's
# include, at any depth, nothing of sim/ (the plant), nor of the layers above it.
get_target_property(magadcs_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(h control/flight_computer.hpp control/attitude_estimator.hpp)
  string(REPLACE "/" "." hname ${h})
  add_test(NAME architecture.${hname}_sees_no_plant
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DHEADER=${PROJECT_SOURCE_DIR}/include/magadcs/${h}
                   "-DINCLUDES=${PROJECT_SOURCE_DIR}/include;${PROJECT_BINARY_DIR}/include;${magadcs_eigen_dirs}"
                   "-DFORBIDDEN=sim;io;assemble;design;campaign;reproduce"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
endforeach()
