# What a person or a script reads of a segmentation: JSON, a report image,
# the files written beside it.
add_library(fv_reports
  output_files.cpp
  segmentation_json.cpp
  segmentation_report.cpp
)
target_include_directories(fv_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_reports PUBLIC fv_skills nlohmann_json::nlohmann_json)
