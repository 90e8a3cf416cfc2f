cmake_minimum_required(VERSION 3.25)
project(friend_vision VERSION 0.1.0 LANGUAGES CXX)

# The machine-vision framework of FRIEND II (see docs/architecture.md).
# Dependency direction: skills, camera, worldmodel know nothing of CORBA;
# server and client depend on them (and, later, on idl).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Benchmarks and the demo are only meaningful optimised.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# Where scripts/setup puts the real opencv-doc sample images (a system
# cache, not part of the tree); the FRIEND_VISION_DATA environment variable
# overrides it at run time (fv::sampleDir(), skills/data_paths.hpp).
set(FV_SAMPLE_DIR "/var/cache/friend-vision/opencv-doc" CACHE PATH
    "Folder holding the opencv-doc sample images")

# The data the programs read at run time, found relative to the running
# program (skills/data_paths.hpp), never through a source path: copied on
# every build to build/share/friend-vision, beside build/friend-vision and
# above build/tests, and installed to PREFIX/share/friend-vision.
set(FV_SHARE_DIR ${PROJECT_BINARY_DIR}/share/friend-vision)
add_custom_target(fv_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/skills/containers ${FV_SHARE_DIR}/containers
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/client/scenarios ${FV_SHARE_DIR}/scenarios
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/camera/scenes ${FV_SHARE_DIR}/scenes
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/client/hmi ${FV_SHARE_DIR}/hmi
  COMMENT "Copying the data to ${FV_SHARE_DIR}"
  VERBATIM)
# The catalogue's model images from the opencv-doc photos (skills/containers),
# for an installed robot, which has no setup cache (fv::sampleDir()).
if(EXISTS ${FV_SAMPLE_DIR}/box.png)
  add_custom_command(TARGET fv_data POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FV_SHARE_DIR}/models
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FV_SAMPLE_DIR}/box.png ${FV_SHARE_DIR}/models/box.png VERBATIM)
endif()
install(DIRECTORY ${FV_SHARE_DIR} DESTINATION share)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(idl)
add_subdirectory(skills)
add_subdirectory(camera)
add_subdirectory(worldmodel)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(packaging)  # install layout, systemd units, the Debian package
# cpack and `cmake --install` install what is built, never build all (the
# tests) first: scripts/package builds the program only.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

option(FV_BUILD_TESTS "Build the tests" ON)
option(FV_BUILD_BENCH "Build the benchmarks" ON)
if(FV_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# Fuzz targets and their regression replays (fuzz/CMakeLists.txt).
option(FV_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(FV_FUZZ OR FV_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(FV_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
