find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_CLIENT REQUIRED IMPORTED_TARGET cpp-httplib)
apmap_add_test(apmap_server_tests
  SOURCES
    server_test.cc
  DEPS apmap::server apmap::storage apmap::locate PkgConfig::HTTPLIB_CLIENT
  PREFIX "server.")

# kill -9 during concurrent ingest, restart: every acknowledged batch complete, none twice.
add_test(NAME server.crash_durability
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crash_durability.sh $<TARGET_FILE:apmap>
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(server.crash_durability PROPERTIES TIMEOUT 300)
