# The small base every layer may use: the two error types, where the data
# is at run time, the version, image checks, a ring of held results and a
# little text.
add_library(fv_base
  camera_mount.cpp
  data_file.cpp
  yaml_reader.cpp
  data_paths.cpp
  held_ring.cpp
  image_checks.cpp
  version.cpp
)
target_include_directories(fv_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_base PUBLIC opencv_core)
target_compile_definitions(fv_base PRIVATE FV_SAMPLE_DIR="${FV_SAMPLE_DIR}")
# On version.cpp only: a new version recompiles one file.
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS FV_VERSION="${PROJECT_VERSION}")
# Every program links fv_base: the data is in build/share/friend-vision
# before any of them runs (fv_data, the top CMakeLists.txt).
add_dependencies(fv_base fv_data)
