# Stereo sources (libdc1394 Bumblebee, file pairs), the RAW16 decode path,
# calibration and rectification. No CORBA here (DESIGN.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET libdc1394-2)

add_library(fv_camera
  calibration.cpp
  dc1394_source.cpp
  file_source.cpp
  raw16.cpp
  rectifying_source.cpp
  scene.cpp
  scene_renderer.cpp
  scene_texture.cpp
  scene_truth.cpp
  stereo_order.cpp
  synthetic_scene.cpp
  synthetic_source.cpp
)
target_include_directories(fv_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_camera PUBLIC ${OpenCV_LIBS} Eigen3::Eigen PRIVATE PkgConfig::DC1394 nlohmann_json::nlohmann_json)
# The built-in synthetic scenes (camera/scenes/*.json) are read from the
# source tree, so the demo runs without any configuration.
target_compile_definitions(fv_camera PRIVATE FV_SCENE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
