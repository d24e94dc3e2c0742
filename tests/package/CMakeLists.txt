# package.deb: `cpack -G DEB` of this build, unpacked and checked (run.sh). Only the default
# build: instrumented (fuzz, sanitizer) binaries are not what gets packaged.
if(APMAP_FUZZ OR APMAP_SANITIZE)
  message(STATUS "package.deb: not registered in instrumented builds (fuzz, sanitize)")
  return()
endif()
add_test(NAME package.deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.deb PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS install)
