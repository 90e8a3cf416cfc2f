# Stereo sources (libdc1394 Bumblebee, file pairs), the RAW16 decode path,
# calibration and rectification, the frame ring. No CORBA and no algorithms
# here (docs/architecture.md, Layers).
find_package(PkgConfig REQUIRED)
# GLOBAL: test_camera_decode checks the decode path against libdc1394 itself.
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET GLOBAL libdc1394-2)

add_library(fv_camera
  calibration.cpp
  mount_calibration.cpp
  dc1394_source.cpp
  file_source.cpp
  frame_store.cpp
  grab_ahead.cpp
  raw16.cpp
  rectifying_source.cpp
  stereo_order.cpp
  thread_priority.cpp
)
target_include_directories(fv_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_camera PUBLIC fv_base ${OpenCV_LIBS} PRIVATE PkgConfig::DC1394)

add_subdirectory(simulator)
add_subdirectory(sources)
