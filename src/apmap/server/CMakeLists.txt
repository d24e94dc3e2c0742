# The crowdsourcing HTTP server (issue 11): routes, auth, limits, metrics, the re-estimation
# worker. cpp-httplib is Debian's shared build (libcpp-httplib-dev); its pkg-config file gives
# the feature macros (OpenSSL, zlib, brotli) the library was compiled with, which must match.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
apmap_add_library(server
  SOURCES
    rate_limiter.cc
    metrics.cc
    site_frame.cc
    map_worker.cc
    server.cc
    static_files.cc
  DEPS apmap::storage apmap::formats apmap::locate apmap::position PkgConfig::HTTPLIB
       GeographicLib::GeographicLib fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)

# The web map's files (static_files.h): the page from the source tree (an installed apmap finds
# <prefix>/share/apmap/map first), Leaflet from Debian's libjs-leaflet.
include(GNUInstallDirs)
set(APMAP_WEB_ROOT "${PROJECT_SOURCE_DIR}/web/map" CACHE PATH "default web map folder (apmap serve --web-root)")
set(APMAP_LEAFLET_DIR "/usr/share/javascript/leaflet" CACHE PATH "Leaflet's folder (apmap serve --leaflet-dir)")
set_property(SOURCE static_files.cc APPEND PROPERTY COMPILE_DEFINITIONS
  APMAP_DEFAULT_WEB_ROOT="${APMAP_WEB_ROOT}" APMAP_DEFAULT_LEAFLET_DIR="${APMAP_LEAFLET_DIR}"
  APMAP_INSTALL_WEB_ROOT_REL="${CMAKE_INSTALL_DATADIR}/apmap/map")
