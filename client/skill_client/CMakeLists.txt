# The skills' calls through the naming service: name resolution, the
# version check at first contact, healing, errors mapped by their code
# (skill_directory), the calls of a cycle (skill_calls), and both behind the
# seam of client/cycle (corba_skills).
add_library(fv_skill_client
  corba_skills.cpp
  skill_calls.cpp
  server_allow_list.cpp
  skill_directory.cpp
)
target_include_directories(fv_skill_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_skill_client PUBLIC fv_cycle fv_corba fv_worldmodel fv_skills)
