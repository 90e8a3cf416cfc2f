include(GoogleTest)

# One executable per feature, named after its file (test_<feature>.cpp).
function(fv_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE fv_client GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FV_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    FV_CLI="$<TARGET_FILE:friend-vision>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Where the data is at run time: the build tree's share folder, overrides, copies of the CLI.
fv_test(test_data_paths)
target_compile_definitions(test_data_paths PRIVATE FV_BUILD_SHARE="${FV_SHARE_DIR}" FV_SAMPLE_DIR="${FV_SAMPLE_DIR}")
add_dependencies(test_data_paths friend-vision)
fv_test(test_colour)
fv_test(test_mask_overlap)
fv_test(test_image_checks)
fv_test(test_characteristic)
fv_test(test_features)
fv_test(test_segmentation)
# Whole segmentations against digests written by the code before the fast paths (issue 10).
fv_test(test_segmentation_exact)
fv_test(test_stereo)
fv_test(test_surface_match)
fv_test(test_object_features)
fv_test(test_evaluate)
fv_test(test_illumination)
# Every candy of smarties.png its own object's blob (issue 13), against the
# instance truth tools/label_smarties.cpp drew (fixtures/smarties_instances.md).
fv_test(test_smarties_instances)
add_executable(fv_label_smarties tools/label_smarties.cpp)
target_link_libraries(fv_label_smarties PRIVATE ${OpenCV_LIBS})
set_target_properties(fv_label_smarties PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
fv_test(test_roi_container)
fv_test(test_roi_pixel)
fv_test(test_roi_synthetic)
target_link_libraries(test_roi_synthetic PRIVATE fv_camera)
fv_test(test_cli_roi)
add_dependencies(test_cli_roi friend-vision)
fv_test(test_cli)
fv_test(test_cli_camera)
add_dependencies(test_cli_camera friend-vision)
add_dependencies(test_cli friend-vision)
# A real rectified pair (issue 13): measure on Middlebury's aloe, beside StereoSGBM.
fv_test(test_measure)
add_dependencies(test_measure friend-vision)

include(${CMAKE_CURRENT_SOURCE_DIR}/camera_tests.cmake OPTIONAL)

# Integration: real omniNames and friend-vision servers (tests/child_process.hpp).
fv_test(test_idl_conversions)
fv_test(test_distributed_skills)
add_dependencies(test_distributed_skills friend-vision)
fv_test(test_frame_following)
add_dependencies(test_frame_following friend-vision)
fv_test(test_grab_ahead)
fv_test(test_thread_priority)

# The World Model (worldmodel/): store, query, faults, migration, concurrency.
fv_test(test_worldmodel_store)
target_link_libraries(test_worldmodel_store PRIVATE fv_worldmodel)
fv_test(test_worldmodel_query)
target_link_libraries(test_worldmodel_query PRIVATE fv_worldmodel)
fv_test(test_worldmodel_faults)
target_link_libraries(test_worldmodel_faults PRIVATE fv_worldmodel)
fv_test(test_worldmodel_migration)
target_link_libraries(test_worldmodel_migration PRIVATE fv_worldmodel)
fv_test(test_worldmodel_concurrency)
target_link_libraries(test_worldmodel_concurrency PRIVATE fv_worldmodel)
# Months of service (issue 14): retention, the space given back, the compact characteristic.
fv_test(test_worldmodel_retention)
target_link_libraries(test_worldmodel_retention PRIVATE fv_worldmodel)
fv_test(test_remote_world_model)
target_link_libraries(test_remote_world_model PRIVATE fv_worldmodel)
add_dependencies(test_remote_world_model friend-vision)
fv_test(test_sequencer)
target_link_libraries(test_sequencer PRIVATE fv_worldmodel)
add_dependencies(test_sequencer friend-vision)
# One system: the skills over CORBA compute what evaluate computes in process.
fv_test(test_one_system)
target_link_libraries(test_one_system PRIVATE fv_worldmodel)
add_dependencies(test_one_system friend-vision)
# Hostile input against a real serve (issue 11): typed answers, no big allocations.
fv_test(test_hostile_input)
target_link_libraries(test_hostile_input PRIVATE fv_worldmodel)
add_dependencies(test_hostile_input friend-vision)
# The wire limits are configurable and a served skill follows them.
fv_test(test_wire_limits)
add_dependencies(test_wire_limits friend-vision)
# Installed on a robot (issue 14): doctor and the config file against a real omniNames and serve.
fv_test(test_doctor)
target_compile_definitions(test_doctor PRIVATE FV_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(test_doctor friend-vision)
fv_test(test_demo)
target_link_libraries(test_demo PRIVATE fv_worldmodel)
add_dependencies(test_demo friend-vision)
# Across hosts (issue 5): omniNames, skills and Sequencer in network namespaces of their own; needs root.
fv_test(test_cross_host)
target_link_libraries(test_cross_host PRIVATE fv_worldmodel)
add_dependencies(test_cross_host friend-vision)
# Who may call (issue 11): serve over SSL with certificates of scripts/make-certs; needs openssl.
fv_test(test_ssl)
target_link_libraries(test_ssl PRIVATE fv_worldmodel)
target_compile_definitions(test_ssl PRIVATE FV_MAKE_CERTS="${PROJECT_SOURCE_DIR}/scripts/make-certs")
add_dependencies(test_ssl friend-vision)
# Load (issue 11): runs the load benchmark briefly and checks its report and World Model.
# One ctest entry for the whole executable: its tests share one 11 s load
# (discovered one by one, each would run a load of its own).
if(FV_BUILD_BENCH)
  add_executable(test_load test_load.cpp)
  target_link_libraries(test_load PRIVATE fv_client fv_worldmodel GTest::gtest_main)
  target_compile_definitions(test_load PRIVATE FV_LOAD="$<TARGET_FILE:fv_bench_load>" FV_CLI="$<TARGET_FILE:friend-vision>"
    FV_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  add_dependencies(test_load fv_bench_load friend-vision)
  add_test(NAME Load COMMAND test_load)
  set_tests_properties(Load PROPERTIES TIMEOUT 300)
endif()
# Faults with real processes (issue 11): servers, omniNames and the Sequencer killed, a full or read-only disk.
fv_test(test_faults)
target_link_libraries(test_faults PRIVATE fv_worldmodel)
add_dependencies(test_faults friend-vision)
# The web HMI (issue 12): its HTTP API against a real hmi server, serve and
# omniNames (one ctest entry: its tests share one set of servers).
add_executable(test_hmi_http test_hmi_http.cpp)
target_link_libraries(test_hmi_http PRIVATE fv_client GTest::gtest_main PkgConfig::HTTPLIB)
target_compile_definitions(test_hmi_http PRIVATE FV_CLI="$<TARGET_FILE:friend-vision>")
add_dependencies(test_hmi_http friend-vision fv_data)
add_test(NAME HmiHttp COMMAND test_hmi_http)
set_tests_properties(HmiHttp PROPERTIES TIMEOUT 120)
# The web HMI in a real browser (issue 12): Debian's chromium driven by
# python3-selenium (Debian's own python, not one on PATH) against real
# servers; screenshots and the click latency in build/test-artifacts/hmi.
add_test(NAME HmiBrowser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_hmi_browser.py
  --cli $<TARGET_FILE:friend-vision> --artifacts ${PROJECT_BINARY_DIR}/test-artifacts/hmi)
set_tests_properties(HmiBrowser PROPERTIES TIMEOUT 120)
