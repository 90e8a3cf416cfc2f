# The Sequencer (a discrete-event controller), its scenarios (task
# knowledge, in scenarios/), and the skills' calls through the naming service,
# behind the seam of client/cycle (corba_skills).
add_library(fv_sequencer
  corba_skills.cpp
  scenario.cpp
  sequencer.cpp
  skill_calls.cpp
  skill_directory.cpp
)
target_include_directories(fv_sequencer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_sequencer PUBLIC fv_cycle fv_corba fv_worldmodel fv_skills PRIVATE nlohmann_json::nlohmann_json)
