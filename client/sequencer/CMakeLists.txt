# The Sequencer (a discrete-event controller) and its scenarios (task
# knowledge, in scenarios/). It calls the skills through the seam of
# client/cycle only, so it links no CORBA: the same Sequencer runs over
# client/skill_client, in process, or on a test's fake.
add_library(fv_sequencer
  scenario.cpp
  sequencer.cpp
)
target_include_directories(fv_sequencer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_sequencer PUBLIC fv_cycle fv_worldmodel fv_skills PRIVATE nlohmann_json::nlohmann_json)
