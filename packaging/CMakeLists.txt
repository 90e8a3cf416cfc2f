# The installed layout (Debian's: /usr/bin, /usr/share/friend-vision,
# /usr/share/doc/friend-vision, /etc/friend-vision, systemd units) and the
# Debian package built from it with CPack (scripts/package, docs/install.md).
include(GNUInstallDirs)

# The config file is /etc/friend-vision/... for the /usr prefix
# (GNUInstallDirs' special case), PREFIX/etc/... for any other.
install(FILES friend-vision.conf DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/friend-vision)
install(PROGRAMS friend-vision-names DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/friend-vision)
install(FILES systemd/friend-vision-names.service systemd/friend-vision-serve@.service systemd/friend-vision.target
        DESTINATION lib/systemd/system)

set(FV_DOC_DIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/friend-vision)
install(FILES ${PROJECT_SOURCE_DIR}/README.md copyright DESTINATION ${FV_DOC_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${FV_DOC_DIR})

# Debian wants the man page and the changelog gzipped (-n: no time stamp,
# so that two builds give the same bytes).
configure_file(friend-vision.1 ${CMAKE_CURRENT_BINARY_DIR}/friend-vision.1 @ONLY)
set(FV_VERSION ${PROJECT_VERSION})
configure_file(changelog ${CMAKE_CURRENT_BINARY_DIR}/changelog @ONLY)
foreach(file friend-vision.1 changelog)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${file}.gz
    COMMAND gzip -9nf -k ${file}
    DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/${file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} VERBATIM)
endforeach()
add_custom_target(fv_package_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/friend-vision.1.gz
                                          ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/friend-vision.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${FV_DOC_DIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME friend-vision)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "friend-vision maintainers <maintainers@users.noreply.friendvision.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "machine vision of the FRIEND II assistive robot")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "friend-vision finds the objects the FRIEND II robot arm grasps (a bottle\n"
    "in the fridge, a glass, a meal-tray handle) by closed-loop segmentation of\n"
    "a region of interest, measures them with a stereo camera and keeps them in\n"
    "an SQLite World Model. Its skills are CORBA servers on an omniORB naming\n"
    "service, started at boot by systemd units, configured in one file.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # friend-vision_<version>_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/friend-vision/friend-vision")
# The run-time libraries, as dpkg-shlibdeps reads them off the binary; the
# naming service and adduser (postinst) by name.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "omniorb-nameserver, adduser")
# The HMI draws the scene in 3D with it; without it the page shows a table only.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libjs-three")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
