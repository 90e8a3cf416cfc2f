# The `friend-vision` commands, their options and configuration file.
add_library(fv_cli
  camera_commands.cpp
  class_commands.cpp
  command_line.cpp
  config_file.cpp
  demo_command.cpp
  doctor_command.cpp
  evaluate_command.cpp
  hmi_commands.cpp
  measure_command.cpp
  mount_commands.cpp
  roi_command.cpp
  run_command.cpp
  scene_commands.cpp
  segment_command.cpp
  client_options.cpp
)
target_include_directories(fv_cli PUBLIC ${PROJECT_SOURCE_DIR})
# Compiled as two sources of eight files each: CLI11 (2.1, header
# only) generates its validators and parser in every file that includes it,
# 5 s a file, which was half of this library's compile time.
set_target_properties(fv_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
target_link_libraries(fv_cli
  PUBLIC fv_server fv_hmi fv_sequencer fv_skill_client fv_reports fv_scene_export fv_processes fv_sources CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(friend-vision main.cpp)
target_link_libraries(friend-vision PRIVATE fv_cli)
# At the top of the build tree, where the README and tests expect it.
set_target_properties(friend-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Installed as PREFIX/bin/friend-vision, which finds its data in
# PREFIX/share/friend-vision (base/data_paths.hpp).
install(TARGETS friend-vision RUNTIME DESTINATION bin)
