# The report (tools/report): the page from a synthetic fixture and its failure cases, and the
# main job's real report checked in headless Chromium. Exit code 77 = skipped (no Chromium).
add_test(NAME report.make  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_report_test.sh make  /usr/bin/python3)
add_test(NAME report.check COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_report_test.sh check /usr/bin/python3)
add_test(NAME report.main_job
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_main_job_test.sh $<TARGET_FILE:magadcs_cli> ${PROJECT_SOURCE_DIR} ok)
add_test(NAME report.hardware_loop
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_main_job_test.sh $<TARGET_FILE:magadcs_cli> ${PROJECT_SOURCE_DIR} hardware)
add_test(NAME report.determination
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_main_job_test.sh $<TARGET_FILE:magadcs_cli> ${PROJECT_SOURCE_DIR} determination)
add_test(NAME report.bad_input
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_main_job_test.sh $<TARGET_FILE:magadcs_cli> ${PROJECT_SOURCE_DIR} bad)
# the operator's view (pointing error, rates, mode, duty and power, measured field) from synthetic
# folders with and without the new history columns, made in the build folder
add_test(NAME report.ops
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ops_report_test.py ${CMAKE_CURRENT_BINARY_DIR}/ops)
set_tests_properties(report.make report.check report.main_job report.hardware_loop report.determination report.bad_input report.ops
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
