find_package(Threads REQUIRED)
add_executable(magadcs_cli main.cpp field_command.cpp simulate_command.cpp design_command.cpp run_command.cpp coil_command.cpp analyze_command.cpp)
set_target_properties(magadcs_cli PROPERTIES OUTPUT_NAME magadcs RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(magadcs_cli PRIVATE magadcs magadcs_options CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)
