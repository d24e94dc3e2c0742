# `cpack -G DEB` in a build tree (docs/server.md "Installing the package"): one Debian package
# `apmap` with everything `cmake --install` puts in place (cmake/Install.cmake) under /usr, plus
# what only a system install wants — component `service`, left out of a plain `cmake --install`
# (EXCLUDE_FROM_ALL) so an install into a prefix never writes /etc:
#   /usr/lib/systemd/system/apmap.service   runs `apmap serve` as user apmap
#   /etc/default/apmap                      its settings (a conffile)
#   postinst / prerm / postrm               the apmap user, /var/lib/apmap (kept on purge)
# Depends is computed by dpkg-shlibdeps from the binary, plus adduser for postinst and
# libjs-leaflet for the web map.
# tests/package/run.sh (ctest package.deb) builds the package and checks it.
install(FILES packaging/apmap.service DESTINATION lib/systemd/system
  COMPONENT service EXCLUDE_FROM_ALL)
install(FILES packaging/apmap.default DESTINATION /etc/default RENAME apmap
  COMPONENT service EXCLUDE_FROM_ALL)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT service EXCLUDE_FROM_ALL)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT service EXCLUDE_FROM_ALL
  FILES_MATCHING PATTERN "*.md")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME apmap)
set(CPACK_PACKAGE_VENDOR "apmap developers")
set(CPACK_PACKAGE_CONTACT "apmap developers <apmap@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "WiFi access point maps from smartphone sensors, and positions from the map")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
set(CPACK_COMPONENTS_ALL Unspecified service)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# libjs-leaflet: the web map (/map/) loads Leaflet from /usr/share/javascript/leaflet.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, libjs-leaflet")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/packaging/postinst ${PROJECT_SOURCE_DIR}/packaging/prerm
  ${PROJECT_SOURCE_DIR}/packaging/postrm ${PROJECT_SOURCE_DIR}/packaging/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
