# The algorithms: plain C++ on OpenCV and Eigen, no CORBA (docs/architecture.md,
# Layers: tested and benchmarked without an ORB). One folder per step.
add_library(fv_skills
  colour/colour.cpp
  segmentation/characteristic.cpp
  segmentation/mask_overlap.cpp
  segmentation/rule_hue_neighbours.cpp
  segmentation/rule_minima.cpp
  segmentation/rule_objects.cpp
  segmentation/rule_regions.cpp
  segmentation/rule_two_populations.cpp
  segmentation/rules_common.cpp
  segmentation/segmentation.cpp
  features/features.cpp
  features/object_features.cpp
  stereo/stereo.cpp
  stereo/surface_match.cpp
  roi/container.cpp
  roi/container_catalogue.cpp
  roi/container_locator.cpp
  roi/container_parts.cpp
  roi/container_pose.cpp
  roi/roi.cpp
  cycle/vision_cycle.cpp
  reconstruction/bar_fit.cpp
  reconstruction/box_fit.cpp
  reconstruction/class_model.cpp
  reconstruction/cylinder_fit.cpp
  reconstruction/reconstruction.cpp
  reconstruction/silhouette.cpp
  scene/planning_scene.cpp
  scene/scene_projection.cpp
)
target_include_directories(fv_skills PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_skills PUBLIC fv_base ${OpenCV_LIBS} Eigen3::Eigen)
