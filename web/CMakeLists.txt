# The web map's static files (issue 11, docs/server.md "Web map"): installed beside the binary
# as <prefix>/share/apmap/map, where an installed `apmap serve` looks first
# (server/static_files.h DefaultWebRoot). Leaflet is not installed: it is Debian's libjs-leaflet
# (APMAP_LEAFLET_DIR), a dependency of the package.
include(GNUInstallDirs)
install(DIRECTORY map/ DESTINATION ${CMAKE_INSTALL_DATADIR}/apmap/map
  FILES_MATCHING PATTERN "*.html" PATTERN "*.js" PATTERN "*.css")
