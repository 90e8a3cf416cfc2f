# The one seam between a vision cycle's callers and the skills (cycle_skills.hpp),
# its in-process implementation (no ORB: the steps of skills/cycle), and the
# healing of connection faults every implementation over a network shares.
add_library(fv_cycle
  cycle_skills.cpp
  healing.cpp
  local_skills.cpp
)
target_include_directories(fv_cycle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_cycle PUBLIC fv_skills fv_camera fv_worldmodel)
