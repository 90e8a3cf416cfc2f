# The synthetic FRIEND scenes: loader, ray-cast renderer, ground truth, and
# the source that serves them as a camera would.
add_library(fv_simulator
  scene.cpp
  scene_renderer.cpp
  scene_texture.cpp
  scene_truth.cpp
  synthetic_scene.cpp
  synthetic_source.cpp
)
target_include_directories(fv_simulator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_simulator PUBLIC fv_camera Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
