# Stereo sources (libdc1394 Bumblebee, file pairs), the RAW16 decode path,
# calibration and rectification. No CORBA here (docs/architecture.md, Layers).
find_package(PkgConfig REQUIRED)
# GLOBAL: test_camera_decode checks the decode path against libdc1394 itself.
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET GLOBAL libdc1394-2)

add_library(fv_camera
  calibration.cpp
  dc1394_source.cpp
  file_source.cpp
  frame_store.cpp
  grab_ahead.cpp
  raw16.cpp
  rectifying_source.cpp
  scene.cpp
  scene_renderer.cpp
  scene_texture.cpp
  scene_truth.cpp
  stereo_order.cpp
  thread_priority.cpp
  synthetic_scene.cpp
  synthetic_source.cpp
)
target_include_directories(fv_camera PUBLIC ${PROJECT_SOURCE_DIR})
# fv_skills for the error types and the data folders (skills/data_paths.hpp:
# the built-in scenes are share/friend-vision/scenes beside the program).
target_link_libraries(fv_camera PUBLIC fv_skills ${OpenCV_LIBS} Eigen3::Eigen PRIVATE PkgConfig::DC1394 nlohmann_json::nlohmann_json)
