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
  stereo_order.cpp
)
target_include_directories(fv_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_camera PUBLIC ${OpenCV_LIBS} Eigen3::Eigen PRIVATE PkgConfig::DC1394)
