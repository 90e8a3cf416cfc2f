# The SQLite World Model: schema, migrations, store and query. No CORBA here
# (docs/architecture.md, Layers); the servant and the Sequencer fill its plain records.
find_package(SQLite3 REQUIRED)

add_library(fv_worldmodel
  characteristic_blob.cpp
  from_skills.cpp
  records.cpp
  retention.cpp
  schema.cpp
  sqlite.cpp
  world_model.cpp
  world_model_read.cpp
)
target_include_directories(fv_worldmodel PUBLIC ${PROJECT_SOURCE_DIR})
# fv_skills is public for from_skills.hpp only; SQLite and JSON stay inside.
target_link_libraries(fv_worldmodel
  PUBLIC fv_skills
  PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json)
