# Fuzz targets: one fuzz_<target>.cpp per input the service
# takes from outside, each defining LLVMFuzzerTestOneInput.
#  - FV_FUZZ=ON (clang, scripts/fuzz): libFuzzer binaries fv_fuzz_<target>,
#    the whole project built with -fsanitize=fuzzer-no-link,address,undefined.
#  - Always with the tests: fv_fuzz_replay_<target>, the same code fed every
#    seed and every input a fuzzing run ever found (fuzz/regressions), a
#    ctest test per target.
set(FV_FUZZ_TARGETS image mask segmentation store_look scenario catalogue class_model calibration scene)

add_library(fv_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(fv_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
# The union of what the targets parse: every input the service takes from outside.
target_link_libraries(fv_fuzz_support PUBLIC fv_server fv_sequencer fv_skill_client)

# The replaying main, compiled once for every target's replay program.
add_library(fv_fuzz_replay_main STATIC replay_main.cpp)
target_link_libraries(fv_fuzz_replay_main PUBLIC fv_fuzz_support)

add_executable(fv_fuzz_seeds make_seeds.cpp)
target_link_libraries(fv_fuzz_seeds PRIVATE fv_fuzz_support)

foreach(target IN LISTS FV_FUZZ_TARGETS)
  if(FV_FUZZ)
    add_executable(fv_fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fv_fuzz_${target} PRIVATE fv_fuzz_support)
    target_link_options(fv_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
  if(FV_BUILD_TESTS)
    add_executable(fv_fuzz_replay_${target} fuzz_${target}.cpp)
    target_link_libraries(fv_fuzz_replay_${target} PRIVATE fv_fuzz_replay_main)
    add_test(NAME FuzzReplay.${target}
             COMMAND fv_fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
endforeach()
