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
  DEPS apmap::storage apmap::formats apmap::locate apmap::position PkgConfig::HTTPLIB
       GeographicLib::GeographicLib fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
