# A camera source and the container catalogue from their spec strings, as
# `serve`, `evaluate`, `measure` and the benchmarks configure them.
add_library(fv_sources stereo_sources.cpp)
target_include_directories(fv_sources PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_sources PUBLIC fv_camera fv_simulator fv_skills)
