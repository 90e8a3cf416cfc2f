# The algorithms: plain C++ on OpenCV and Eigen, no CORBA (docs/architecture.md,
# Layers: tested and benchmarked without an ORB).
add_library(fv_skills
  colour.cpp
  container.cpp
  container_catalogue.cpp
  container_locator.cpp
  container_pose.cpp
  data_paths.cpp
  characteristic.cpp
  features.cpp
  image_checks.cpp
  mask_overlap.cpp
  roi.cpp
  object_features.cpp
  segmentation.cpp
  stereo.cpp
  surface_match.cpp
  vision_cycle.cpp
  version.cpp
)
target_include_directories(fv_skills PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_skills PUBLIC ${OpenCV_LIBS} Eigen3::Eigen)
target_compile_definitions(fv_skills PRIVATE FV_SAMPLE_DIR="${FV_SAMPLE_DIR}")
# On version.cpp only: a new version recompiles one file.
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS FV_VERSION="${PROJECT_VERSION}")
# Every program links fv_skills: the data is in build/share/friend-vision
# before any of them runs (fv_data, the top CMakeLists.txt).
add_dependencies(fv_skills fv_data)
