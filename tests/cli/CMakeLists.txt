# One ctest test per case of cli_test.sh. A case whose reference data is absent (../shared, the
# npm package geomagnetism's NOAA test values) exits 77, which ctest reports as skipped, not
# passed.
foreach(case version help single_point json bad_line extrapolate_warns bad_header unknown_model bad_point field_default_igrf14 frames simulate simulate_bad
    coil_table_a2 coil_bad gg_stability slew pitch_field
    robustness_bad robustness_run design_orbits optimize_constrained_bad tune tune_bad
    field_numbers field_overflow impossible_times slew_extreme work_bounds yaml_keys folders_as_files
    scenario_names optimize_model_path)
  add_test(NAME cli.${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:magadcs_cli> ${case} ${MAGADCS_SHARED_DIR}
                   ${MAGADCS_GEOMAGNETISM_DIR})
  set_tests_properties(cli.${case} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
