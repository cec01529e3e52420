find_package(Threads REQUIRED)
# magadcs field's evaluation and CSV reader: the command and the fuzz harness of fuzz/ share it.
add_library(magadcs_field_cli STATIC field_eval.cpp)
target_include_directories(magadcs_field_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(magadcs_field_cli PUBLIC magadcs magadcs_options PRIVATE nlohmann_json::nlohmann_json)
add_executable(magadcs_cli main.cpp field_command.cpp simulate_command.cpp design_command.cpp run_command.cpp coil_command.cpp analyze_command.cpp campaign_command.cpp)
set_target_properties(magadcs_cli PROPERTIES OUTPUT_NAME magadcs RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(magadcs_cli PRIVATE magadcs magadcs_field_cli magadcs_options CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)
