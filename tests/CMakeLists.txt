include(GoogleTest)

# Tests by level, one executable per feature (test_<feature>.cpp), each
# linking the smallest libraries it needs:
#   unit/         one library in process, no other process (ctest -L unit)
#   integration/  real omniNames and `friend-vision serve` processes (-L integration)
#   system/       the installed-style CLI, the demo, hosts, the load and the browser (-L system)
# Shared fixtures and helpers are in support/, data in fixtures/.
#
# The tests' own code is compiled at -O1 with line tables only (-g1): it
# checks, it does not compute, and the libraries it calls keep the build's
# -O2 -g. That halves the compile time of the tests, which is most of the build.
set(FV_TEST_COMPILE_OPTIONS -O1 -g1)

# The compile options and definitions of every test (and of the
# precompiled header they share, which must be built as they are).
function(fv_test_flags target)
  target_compile_options(${target} PRIVATE ${FV_TEST_COMPILE_OPTIONS})
  target_compile_definitions(${target} PRIVATE
    FV_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    FV_CLI="$<TARGET_FILE:friend-vision>")
endfunction()

# What nearly every test includes, precompiled once and reused by each:
# GoogleTest, OpenCV's core and imgproc, the standard library's common
# headers (1 s of every test file's compile). A test that links the CORBA
# libraries shares a second one with the IDL's stubs and omniORB on top
# (omniORB's headers make a program link omniORB, so no other test may);
# the rest see only what they include.
set(FV_TEST_HEADERS
  <gtest/gtest.h> <opencv2/core.hpp> <opencv2/imgproc.hpp>
  <filesystem> <fstream> <memory> <string> <thread> <vector>)
add_library(fv_test_headers OBJECT support/precompiled_headers.cpp)
target_link_libraries(fv_test_headers PRIVATE ${OpenCV_LIBS} GTest::gtest)
fv_test_flags(fv_test_headers)
target_precompile_headers(fv_test_headers PRIVATE ${FV_TEST_HEADERS})
add_library(fv_test_corba_headers OBJECT support/precompiled_headers.cpp)
target_link_libraries(fv_test_corba_headers PRIVATE fv_corba ${OpenCV_LIBS} GTest::gtest)
fv_test_flags(fv_test_corba_headers)
target_precompile_headers(fv_test_corba_headers PRIVATE ${FV_TEST_HEADERS} <idl/corba/idl_conversions.hpp>)

# What every test target shares: its support folder, its compile options,
# the precompiled headers, the fixtures' and the program's paths.
function(fv_test_target level name)
  add_executable(${name} ${level}/${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${ARGN} ${OpenCV_LIBS} GTest::gtest_main)
  fv_test_flags(${name})
  set(corba ${ARGN})
  list(FILTER corba INCLUDE REGEX "^fv_(corba|skill_client|server|hmi|cli)$")
  if(corba)
    target_precompile_headers(${name} REUSE_FROM fv_test_corba_headers)
  else()
    target_precompile_headers(${name} REUSE_FROM fv_test_headers)
  endif()
endfunction()

# The order ctest starts tests in on a fresh build, which has no record of
# their times: the longest first (programs and servers), the unit tests to
# fill the cores at the end. A later run orders by the times it measured.
set(FV_TEST_COST_unit 1)
set(FV_TEST_COST_integration 10)
set(FV_TEST_COST_system 20)
set(FV_TEST_COST_whole 100)

function(fv_test level name)
  fv_test_target(${level} ${name} ${ARGN})
  if(NOT level STREQUAL "unit")
    add_dependencies(${name} friend-vision)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${level} COST ${FV_TEST_COST_${level}})
endfunction()

# One ctest entry for a whole executable whose tests share one set of
# servers (SetUpTestSuite), or one costly set of inputs: run apart, each of
# its tests would start its own naming service, servers and certificates
# (or render its own 30 pairs), five times the suite's time.
# Every test still runs and is reported by name in the entry's output.
function(fv_test_whole level name test timeout)
  fv_test_target(${level} ${name} ${ARGN})
  add_dependencies(${name} friend-vision fv_data)
  add_test(NAME ${test} COMMAND ${name})
  set_tests_properties(${test} PROPERTIES TIMEOUT ${timeout} LABELS ${level} COST ${FV_TEST_COST_whole})
endfunction()

## Unit
fv_test(unit test_image_checks fv_base)
fv_test(unit test_held_ring fv_base)
fv_test(unit test_server_allow_list fv_skill_client)
fv_test(unit test_class_models fv_simulator fv_worldmodel)
# Five of its tests share the 40 pairs they render and run the pipeline on.
fv_test_whole(unit test_reconstruction Reconstruction 300 fv_simulator fv_skills)
fv_test(unit test_colour fv_skills)
fv_test(unit test_characteristic fv_skills)
fv_test(unit test_mask_overlap fv_skills)
fv_test(unit test_features fv_skills)
fv_test(unit test_segmentation fv_simulator fv_skills)
# Whole segmentations against digests written by the reference (per-increment) code.
fv_test(unit test_segmentation_exact fv_simulator fv_skills)
fv_test(unit test_stereo fv_skills)
fv_test(unit test_surface_match fv_skills)
fv_test(unit test_object_features fv_skills)
fv_test(unit test_illumination fv_skills)
# Every candy of smarties.png its own object's blob, against the instance truth
# tools/label_smarties.cpp drew (fixtures/smarties_instances.md).
fv_test(unit test_smarties_instances fv_skills)
add_executable(fv_label_smarties tools/label_smarties.cpp)
target_link_libraries(fv_label_smarties PRIVATE ${OpenCV_LIBS})
set_target_properties(fv_label_smarties PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
fv_test(unit test_roi_container fv_skills)
fv_test(unit test_roi_pixel fv_skills)
fv_test(unit test_roi_synthetic fv_simulator fv_skills)
fv_test(unit test_container_parts fv_simulator fv_skills)
fv_test(unit test_scene_export fv_simulator fv_skills fv_scene_export TinyGLTF::TinyGLTF)
fv_test(unit test_scene_projection fv_simulator fv_skills)
fv_test(unit test_camera_calibration fv_camera)
fv_test(unit test_camera_mount fv_base)
fv_test(unit test_mount_calibration fv_camera)
fv_test(unit test_camera_dc1394 fv_camera)
fv_test(unit test_camera_decode fv_camera)
# The decode path against libdc1394 called directly.
target_link_libraries(test_camera_decode PRIVATE PkgConfig::DC1394)
fv_test(unit test_camera_file_source fv_camera)
fv_test(unit test_scene_loader fv_simulator)
target_link_libraries(test_scene_loader PRIVATE nlohmann_json::nlohmann_json)
fv_test(unit test_scene_render fv_simulator)
target_link_libraries(test_scene_render PRIVATE nlohmann_json::nlohmann_json)
fv_test(unit test_scene_source fv_simulator)
target_link_libraries(test_scene_source PRIVATE nlohmann_json::nlohmann_json)
fv_test(unit test_grab_ahead fv_sources)
fv_test(unit test_thread_priority fv_sources)
fv_test(unit test_idl_conversions fv_corba)
fv_test(unit test_worldmodel_store fv_worldmodel)
fv_test(unit test_worldmodel_query fv_worldmodel)
fv_test(unit test_worldmodel_faults fv_worldmodel)
fv_test(unit test_worldmodel_migration fv_worldmodel)
fv_test(unit test_worldmodel_concurrency fv_worldmodel)
fv_test(unit test_worldmodel_retention fv_worldmodel)
fv_test(unit test_evaluate fv_cli)
# The in-process skills against the cycle's steps, without an ORB.
fv_test(unit test_local_skills fv_cycle fv_sources)
# The Sequencer's logic on scripted skills (tests/support/scripted_skills.hpp): no process.
fv_test(unit test_sequencer_logic fv_sequencer)
# The HMI's click on scripted skills: no process.
fv_test(unit test_hmi_click fv_hmi)

## Integration: real omniNames and `friend-vision serve` processes
fv_test_whole(integration test_distributed_skills DistributedSkills 300 fv_processes fv_skill_client)
fv_test_whole(integration test_held_segmentations HeldSegmentations 300 fv_corba fv_processes)
fv_test(integration test_frame_following fv_processes fv_server)
fv_test(integration test_remote_world_model fv_corba fv_processes)
fv_test(integration test_sequencer fv_processes fv_worldmodel)
fv_test(integration test_one_system fv_processes fv_server)
fv_test(integration test_scene_over_corba fv_processes fv_server fv_simulator)
fv_test_whole(integration test_hostile_input HostileInput 300 fv_corba fv_processes)
fv_test_whole(integration test_wire_limits WireLimits 300 fv_corba fv_processes)
fv_test(integration test_faults fv_processes fv_skill_client)
# The ErrorInfo of every exception: codes, fields, limits, retries, caps.
fv_test_whole(integration test_error_codes ErrorCodes 300 fv_processes fv_skill_client)
# A cycle's lease on its pair: kept, bounded, released, and the viewer's latest.
fv_test_whole(integration test_frame_leases FrameLeases 300 fv_processes fv_skill_client)
# Who may call: serve over SSL with certificates of scripts/make-certs; needs openssl.
fv_test_whole(integration test_ssl Ssl 300 fv_corba fv_processes)
target_compile_definitions(test_ssl PRIVATE FV_MAKE_CERTS="${PROJECT_SOURCE_DIR}/scripts/make-certs")
# A peer of interface version 1 (support/idl_v1: the IDL before ids carried a
# version), its own program: both versions generate the same C++ names.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OMNIORB_ONLY REQUIRED IMPORTED_TARGET omniORB4)
set(FV_IDL_V1_GEN ${CMAKE_CURRENT_BINARY_DIR}/idl_v1/gen/idl)
add_custom_command(
  OUTPUT ${FV_IDL_V1_GEN}/friend_vision.hh ${FV_IDL_V1_GEN}/friend_visionSK.cc
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FV_IDL_V1_GEN}
  COMMAND ${OMNIIDL} -bcxx -Wbh=.hh -Wbs=SK.cc -C${FV_IDL_V1_GEN} ${CMAKE_CURRENT_SOURCE_DIR}/support/idl_v1/friend_vision.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/idl_v1/friend_vision.idl
  COMMENT "omniidl the version-1 IDL")
add_executable(fv_v1_peer support/idl_v1/v1_peer.cpp ${FV_IDL_V1_GEN}/friend_visionSK.cc)
target_include_directories(fv_v1_peer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/idl_v1/gen)
target_link_libraries(fv_v1_peer PRIVATE PkgConfig::OMNIORB_ONLY)
set_source_files_properties(${FV_IDL_V1_GEN}/friend_visionSK.cc PROPERTIES COMPILE_OPTIONS -w)
fv_test_whole(integration test_interface_version InterfaceVersion 300 fv_processes fv_skill_client)
target_compile_definitions(test_interface_version PRIVATE FV_V1_PEER="$<TARGET_FILE:fv_v1_peer>")
add_dependencies(test_interface_version fv_v1_peer)
# The web HMI's HTTP API against a real hmi server, serve and omniNames.
fv_test_whole(integration test_hmi_http HmiHttp 120 fv_corba fv_processes fv_simulator PkgConfig::HTTPLIB)

## System: the program as a user runs it
# Where the data is at run time: the build tree's share folder, overrides, copies of the CLI.
fv_test(system test_data_paths fv_base)
target_compile_definitions(test_data_paths PRIVATE FV_BUILD_SHARE="${FV_SHARE_DIR}" FV_SAMPLE_DIR="${FV_SAMPLE_DIR}")
fv_test(system test_cli fv_base)
fv_test(system test_cli_roi fv_base)
fv_test(system test_cli_camera fv_camera)
fv_test(system test_cli_mount fv_simulator)
# A real rectified pair: measure on Middlebury's aloe, beside StereoSGBM.
fv_test(system test_measure fv_simulator fv_skills)
fv_test(system test_demo fv_processes fv_worldmodel)
fv_test_whole(system test_cli_scene SceneExportCli 240 fv_simulator fv_scene_export fv_processes)
# Installed on a robot: doctor and the config file against a real omniNames and serve.
fv_test_whole(system test_doctor Doctor 300 fv_corba fv_processes fv_simulator)
target_compile_definitions(test_doctor PRIVATE FV_PROJECT_VERSION="${PROJECT_VERSION}")
# Across hosts: omniNames, skills and Sequencer in network namespaces of their own; needs root.
# One heal policy: each client of the naming service heals a server or a naming service that was down.
fv_test_whole(system test_client_healing ClientHealing 600 fv_corba fv_processes fv_simulator PkgConfig::HTTPLIB)
# The naming service guarded: an impostor bound under a skill's name is refused.
fv_test_whole(system test_naming_guard NamingGuard 300 fv_corba fv_processes PkgConfig::HTTPLIB)
fv_test(system test_cross_host fv_processes fv_worldmodel fv_corba)
# A remote writer for the cross-host test: stores one look into a WorldModel.
add_executable(fv_store_look tools/store_look.cpp)
target_include_directories(fv_store_look PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(fv_store_look PRIVATE fv_corba fv_skills GTest::gtest)
fv_test_flags(fv_store_look)
set_target_properties(fv_store_look PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# A slowloris attacker from another host, for the connections-per-host limit.
add_executable(fv_half_sent_connections tools/half_sent_connections.cpp)
target_include_directories(fv_half_sent_connections PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
fv_test_flags(fv_half_sent_connections)
set_target_properties(fv_half_sent_connections PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(test_cross_host fv_store_look fv_half_sent_connections)
target_compile_definitions(test_cross_host PRIVATE FV_STORE_LOOK="$<TARGET_FILE:fv_store_look>"
                                                   FV_HALF_SENT="$<TARGET_FILE:fv_half_sent_connections>")
# Load: runs the load benchmark briefly and checks its report and World Model
# (one ctest entry: its tests share one 11 s load).
if(FV_BUILD_BENCH)
  fv_test_whole(system test_load Load 300 fv_processes fv_worldmodel)
  target_compile_definitions(test_load PRIVATE FV_LOAD="$<TARGET_FILE:fv_bench_load>")
  add_dependencies(test_load fv_bench_load)
endif()
# The web HMI in a real browser: Debian's chromium driven by python3-selenium
# (Debian's own python, not one on PATH) against real servers; screenshots
# and the click latency in build/test-artifacts/hmi.
add_test(NAME HmiBrowser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/browser/test_hmi_browser.py
  --cli $<TARGET_FILE:friend-vision> --artifacts ${PROJECT_BINARY_DIR}/test-artifacts/hmi)
set_tests_properties(HmiBrowser PROPERTIES TIMEOUT 120 LABELS system COST ${FV_TEST_COST_whole})
