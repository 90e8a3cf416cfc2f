# The CLI (and, later, the Sequencer and HMI client).
add_library(fv_client
  camera_commands.cpp
  config_file.cpp
  demo_command.cpp
  doctor_command.cpp
  evaluate_command.cpp
  hmi_actions.cpp
  hmi_commands.cpp
  hmi_server.cpp
  measure_command.cpp
  output_files.cpp
  run_command.cpp
  scenario.cpp
  roi_command.cpp
  segment_command.cpp
  segmentation_json.cpp
  scene_commands.cpp
  segmentation_report.cpp
  sequencer.cpp
  skill_calls.cpp
  skill_directory.cpp
  tls_options.cpp
)
target_include_directories(fv_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_client PUBLIC fv_skills fv_camera fv_server fv_worldmodel nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(friend-vision main.cpp)
target_link_libraries(friend-vision PRIVATE fv_client CLI11::CLI11)
# At the top of the build tree, where the README and tests expect it.
set_target_properties(friend-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Installed as PREFIX/bin/friend-vision, which finds its data in
# PREFIX/share/friend-vision (skills/data_paths.hpp).
install(TARGETS friend-vision RUNTIME DESTINATION bin)

# The web HMI's HTTP server: Debian's cpp-httplib (its header and the
# library built with it, with the same definitions: pkg-config's).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
target_link_libraries(fv_client PRIVATE PkgConfig::HTTPLIB)
