# The algorithms: plain C++ on OpenCV and Eigen, no CORBA (DESIGN.md).
add_library(fv_skills
  colour.cpp
  container.cpp
  container_catalogue.cpp
  container_pose.cpp
  characteristic.cpp
  features.cpp
  roi.cpp
  object_features.cpp
  segmentation.cpp
  stereo.cpp
)
target_include_directories(fv_skills PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_skills PUBLIC ${OpenCV_LIBS} Eigen3::Eigen)
