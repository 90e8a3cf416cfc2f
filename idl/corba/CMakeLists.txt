# The CORBA layer that servants and clients share: the ORB and the naming
# service, the SSL transport, the wire limits, and the IDL <-> core-type
# conversions that check everything that comes from the wire.
add_library(fv_corba
  connection_guard.cpp
  feature_conversions.cpp
  frame_conversions.cpp
  giop_address.cpp
  image_conversions.cpp
  interface_version.cpp
  object_endpoints.cpp
  orb_runtime.cpp
  tls_transport.cpp
  reconstruction_conversions.cpp
  roi_conversions.cpp
  scene_conversions.cpp
  segmentation_conversions.cpp
  wire_checks.cpp
  wire_error.cpp
  wire_limits.cpp
  world_model_conversions.cpp
)
target_include_directories(fv_corba PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fv_corba PUBLIC fv_idl fv_skills fv_camera fv_worldmodel)

# omniORB's SSL transport (Debian's libomniorb4-2 ships libomnisslTP4; no
# pkg-config module) on OpenSSL (libssl-dev).
find_package(OpenSSL REQUIRED)
find_library(OMNISSLTP omnisslTP4 REQUIRED)
target_link_libraries(fv_corba PUBLIC ${OMNISSLTP} OpenSSL::SSL OpenSSL::Crypto)
