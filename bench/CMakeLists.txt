# Speed and corner accuracy of DefineROI (docs/roi.md). Run by hand,
#   build/fv_bench_roi --benchmark_min_time=1
add_executable(fv_bench_roi bench_roi.cpp)
target_link_libraries(fv_bench_roi PRIVATE fv_skills benchmark::benchmark)
target_compile_definitions(fv_bench_roi PRIVATE
  FV_SAMPLE_DIR="${FV_SAMPLE_DIR}"
  FV_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures")
set_target_properties(fv_bench_roi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
