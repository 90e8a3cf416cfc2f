# Speed and memory of the closed-loop segmentation (docs/results.md,
# "Segmentation speed"). Not registered with ctest: run it by hand,
#   build/fv_bench --benchmark_min_time=0.5
add_executable(fv_bench bench_segmentation.cpp)
target_link_libraries(fv_bench PRIVATE fv_skills benchmark::benchmark)
# The heap counter replaces malloc and friends in this executable; export
# them so that OpenCV's and libstdc++'s allocations go through it too.
set_target_properties(fv_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  ENABLE_EXPORTS ON)

# Speed and corner accuracy of DefineROI (docs/roi.md). Run by hand,
#   build/fv_bench_roi --benchmark_min_time=1
add_executable(fv_bench_roi bench_roi.cpp)
target_link_libraries(fv_bench_roi PRIVATE fv_skills benchmark::benchmark)
target_compile_definitions(fv_bench_roi PRIVATE
  FV_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures")
set_target_properties(fv_bench_roi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Speed of grab + decode + rectify and of the stereo measurement
# (docs/results-metric.md). Run by hand,
#   build/fv_bench_camera --benchmark_min_time=1
add_executable(fv_bench_camera bench_camera.cpp)
target_link_libraries(fv_bench_camera PRIVATE fv_simulator fv_skills benchmark::benchmark)
set_target_properties(fv_bench_camera PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# One monitor cycle over CORBA on loopback against the same cycle in process
# (docs/results-cycle.md). Starts its own omniNames and
# `friend-vision serve`. Run by hand,
#   build-cycle/fv_bench_cycle --benchmark_min_time=2
add_executable(fv_bench_cycle bench_cycle.cpp)
target_link_libraries(fv_bench_cycle PRIVATE fv_processes fv_skill_client fv_sources benchmark::benchmark)
target_compile_definitions(fv_bench_cycle PRIVATE FV_CLI="$<TARGET_FILE:friend-vision>")
add_dependencies(fv_bench_cycle friend-vision)
set_target_properties(fv_bench_cycle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The monitor cycle across hosts on 1 Gbit/s links (docs/results.md, "Speed
# across hosts"): network namespaces and tc of its own, needs
# root. Run by hand,
#   build/fv_bench_cross_host [CYCLES]
add_executable(fv_bench_cross_host bench_cross_host.cpp)
target_link_libraries(fv_bench_cross_host PRIVATE fv_processes fv_sequencer fv_skill_client fv_sources)
target_compile_definitions(fv_bench_cross_host PRIVATE FV_CLI="$<TARGET_FILE:friend-vision>")
add_dependencies(fv_bench_cross_host friend-vision)
set_target_properties(fv_bench_cross_host PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Load: Sequencer-like and HMI-like client processes against one
# serve on loopback for a bounded time (docs/results.md, "Load"); tests/system/test_load.cpp
# runs it briefly. By hand,
#   build/fv_bench_load --sequencers 2 --hmis 2 --seconds 20
add_executable(fv_bench_load bench_load.cpp load_clients.cpp)
target_link_libraries(fv_bench_load PRIVATE fv_processes fv_sequencer fv_skill_client)
target_compile_definitions(fv_bench_load PRIVATE FV_CLI="$<TARGET_FILE:friend-vision>")
add_dependencies(fv_bench_load friend-vision)
set_target_properties(fv_bench_load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Good calls to a real serve under attack: none, 1000 awaitNewer callers,
# 200 slowloris connections (docs/results.md, Good calls under attack):
#   build/fv_bench_attack --seconds 20
add_executable(fv_bench_attack bench_attack.cpp)
target_link_libraries(fv_bench_attack PRIVATE fv_processes fv_skill_client fv_server)
target_compile_definitions(fv_bench_attack PRIVATE FV_CLI="$<TARGET_FILE:friend-vision>")
add_dependencies(fv_bench_attack friend-vision)
set_target_properties(fv_bench_attack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# A million looks in a World Model: file size, store and query
# times at 1k, 10k, 100k, 1M looks (docs/results.md). Run by hand,
#   build/fv_bench_world_model [LOOKS] [--keep-looks N] [--file PATH]
add_executable(fv_bench_world_model bench_world_model.cpp)
target_link_libraries(fv_bench_world_model PRIVATE fv_worldmodel)
set_target_properties(fv_bench_world_model PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The standing cylinders beside the Point Cloud Library's RANSAC cylinder
# on the SGBM cloud of the same masks (docs/results.md, "Beside PCL").
# Built only where PCL is found: `scripts/setup --peers` installs
# libpcl-dev (about 270 packages, so not in the default set-up). By hand,
#   build/fv_bench_pcl [--scene NAME]... [--lighting NAME]...
# PCL's features pull its 2d module, whose optional VTK Debian's config
# cannot load without MPI found first ("VTK::mpi ... MPI::MPI_C not
# found", a generate error): the benchmark draws nothing, so VTK stays out.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.10 QUIET COMPONENTS common kdtree search features sample_consensus segmentation)
if(PCL_FOUND)
  add_executable(fv_bench_pcl bench_pcl_cylinder.cpp)
  target_include_directories(fv_bench_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(fv_bench_pcl PRIVATE fv_simulator fv_skills ${PCL_LIBRARIES})
  set_target_properties(fv_bench_pcl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  message(STATUS "PCL ${PCL_VERSION} found: building fv_bench_pcl")
else()
  message(STATUS "PCL not found: fv_bench_pcl is not built (scripts/setup --peers installs it)")
endif()

# The scene of a World Model of 1000 looks, in process and over CORBA
# (docs/results.md, "The scene"). Starts its own omniNames and
# `friend-vision serve --skills WorldModel`. Run by hand,
#   build/fv_bench_scene [LOOKS]
add_executable(fv_bench_scene bench_scene.cpp)
target_link_libraries(fv_bench_scene PRIVATE fv_processes fv_scene_export fv_skill_client fv_worldmodel)
target_compile_definitions(fv_bench_scene PRIVATE FV_CLI="$<TARGET_FILE:friend-vision>")
add_dependencies(fv_bench_scene friend-vision)
set_target_properties(fv_bench_scene PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
