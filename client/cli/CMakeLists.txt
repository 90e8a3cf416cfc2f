# The `friend-vision` commands, their options and configuration file.
add_library(fv_cli
  camera_commands.cpp
  config_file.cpp
  demo_command.cpp
  doctor_command.cpp
  evaluate_command.cpp
  hmi_commands.cpp
  measure_command.cpp
  roi_command.cpp
  run_command.cpp
  scene_commands.cpp
  segment_command.cpp
  tls_options.cpp
)
target_include_directories(fv_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_cli
  PUBLIC fv_server fv_hmi fv_sequencer fv_skill_client fv_reports fv_processes fv_sources CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(friend-vision main.cpp)
target_link_libraries(friend-vision PRIVATE fv_cli)
# At the top of the build tree, where the README and tests expect it.
set_target_properties(friend-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Installed as PREFIX/bin/friend-vision, which finds its data in
# PREFIX/share/friend-vision (base/data_paths.hpp).
install(TARGETS friend-vision RUNTIME DESTINATION bin)
