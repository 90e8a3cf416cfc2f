# The IDL, compiled by omniidl at build time into stubs and skeletons.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OMNIORB REQUIRED IMPORTED_TARGET omniORB4)
find_program(OMNIIDL omniidl REQUIRED)

# friend_vision.idl includes one file a concept (friend_vision/*.idl);
# -Wbinline generates them all into one header and one stub file.
set(FV_IDL ${CMAKE_CURRENT_SOURCE_DIR}/friend_vision.idl)
file(GLOB FV_IDL_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/friend_vision/*.idl)
set(FV_IDL_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen/idl)
add_custom_command(
  OUTPUT ${FV_IDL_GEN}/friend_vision.hh ${FV_IDL_GEN}/friend_visionSK.cc
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FV_IDL_GEN}
  COMMAND ${OMNIIDL} -bcxx -Wbh=.hh -Wbs=SK.cc -Wbinline -I${CMAKE_CURRENT_SOURCE_DIR} -C${FV_IDL_GEN} ${FV_IDL}
  # A union's member cut short on the wire leaked whole (the script says how).
  COMMAND ${CMAKE_COMMAND} -DFILE=${FV_IDL_GEN}/friend_visionSK.cc -P ${CMAKE_CURRENT_SOURCE_DIR}/patch_union_unmarshal.cmake
  DEPENDS ${FV_IDL} ${FV_IDL_PARTS} ${CMAKE_CURRENT_SOURCE_DIR}/patch_union_unmarshal.cmake
  COMMENT "omniidl friend_vision.idl")

add_library(fv_idl ${FV_IDL_GEN}/friend_visionSK.cc ${FV_IDL_GEN}/friend_vision.hh)
# "#include "idl/friend_vision.hh"" from the generated folder's parent.
target_include_directories(fv_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(fv_idl PUBLIC PkgConfig::OMNIORB)
# Generated code: not ours to warn about.
target_compile_options(fv_idl PRIVATE -w)

# The CORBA layer the servants and the clients share.
add_subdirectory(corba)
