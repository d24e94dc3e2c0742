# The web map (issue 11, docs/server.md "Web map"): its static routes in-process, and the page
# itself in headless chromium against a real `apmap serve` (skipped when chromium is absent).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_WEB REQUIRED IMPORTED_TARGET cpp-httplib)
apmap_add_test(apmap_web_tests
  SOURCES
    static_files_test.cc
  DEPS apmap::server PkgConfig::HTTPLIB_WEB)

add_test(NAME web.map
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/map_browser.sh $<TARGET_FILE:apmap> ${APMAP_WEB_ROOT}
          ${APMAP_LEAFLET_DIR} ${CMAKE_CURRENT_BINARY_DIR}/web_map_out
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(web.map PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77)

# The web map's folders are checked on the command line (exit 2 before anything starts).
apmap_add_cli_test(serve_floor_dir_missing EXIT 2 STDERR "--floor-dir: Directory does not exist"
  COMMAND serve --db ${CMAKE_CURRENT_BINARY_DIR}/unused.db --floor-dir /nonexistent/floors)
apmap_add_cli_test(serve_leaflet_dir_missing EXIT 2 STDERR "--leaflet-dir: Directory does not exist"
  COMMAND serve --db ${CMAKE_CURRENT_BINARY_DIR}/unused.db --leaflet-dir /nonexistent/leaflet)
