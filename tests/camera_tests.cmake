# The camera tests, included from tests/CMakeLists.txt. Paths go through
# CMAKE_CURRENT_LIST_DIR so the fragment works from wherever it is included.
include(GoogleTest)

foreach(name IN ITEMS decode calibration dc1394 file_source)
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/test_camera_${name}.cpp)
    add_executable(test_camera_${name} ${CMAKE_CURRENT_LIST_DIR}/test_camera_${name}.cpp)
    target_link_libraries(test_camera_${name} PRIVATE fv_camera GTest::gtest_main)
    # test_camera_decode checks the decode path against libdc1394 called directly.
    target_link_libraries(test_camera_${name} PRIVATE PkgConfig::DC1394)
    gtest_discover_tests(test_camera_${name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The synthetic scenes: loader, renderer and ground truth, the source.
foreach(name IN ITEMS loader render source)
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/test_scene_${name}.cpp)
    add_executable(test_scene_${name} ${CMAKE_CURRENT_LIST_DIR}/test_scene_${name}.cpp)
    target_link_libraries(test_scene_${name} PRIVATE fv_camera nlohmann_json::nlohmann_json GTest::gtest_main)
    gtest_discover_tests(test_scene_${name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
