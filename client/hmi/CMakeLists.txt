# The web HMI: an HTTP server (Debian's cpp-httplib, a shared library with
# pkg-config's definitions) that makes the user's remote calls, and its page
# (page/, installed as share/friend-vision/hmi).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(fv_hmi
  hmi_actions.cpp
  hmi_scene.cpp
  hmi_server.cpp
)
target_include_directories(fv_hmi PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_hmi PUBLIC fv_sequencer fv_skill_client fv_reports fv_scene_export PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
