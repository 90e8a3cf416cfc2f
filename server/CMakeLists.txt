# Servants (thin: IDL <-> skills types, errors to IDL exceptions), ORB and
# naming-service bootstrap, and `friend-vision serve`.
add_library(fv_server
  frame_access.cpp
  idl_conversions.cpp
  wire_limits.cpp
  caller_identity.cpp
  orb_runtime.cpp
  serve.cpp
  skill_servants.cpp
  stereo_sources.cpp
  tls_transport.cpp
  world_model_servant.cpp
)
target_include_directories(fv_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_server PUBLIC fv_idl fv_skills fv_camera fv_worldmodel)

# omniORB's SSL transport (Debian's libomniorb4-2 ships libomnisslTP4; no
# pkg-config module) on OpenSSL (libssl-dev).
find_package(OpenSSL REQUIRED)
find_library(OMNISSLTP omnisslTP4 REQUIRED)
target_link_libraries(fv_server PUBLIC ${OMNISSLTP} OpenSSL::SSL OpenSSL::Crypto)
