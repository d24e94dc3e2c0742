# install.consumer: builds a C and a C++ program against an installed copy of this build
# (run.sh; the programs are c_program/ and cxx_program/, each its own CMake project).
if(APMAP_FUZZ OR APMAP_SANITIZE)
  # The fuzz and sanitizer builds' libraries carry instrumentation (libFuzzer coverage,
  # ASan/UBSan) whose runtime no ordinary consumer links; the default build (`make test`) runs
  # the test, which is the build that gets installed.
  message(STATUS "install.consumer: not registered in instrumented builds (fuzz, sanitize)")
  return()
endif()
add_test(NAME install.consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_GENERATOR}
          ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${CMAKE_INSTALL_LIBDIR})
set_tests_properties(install.consumer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
  LABELS install)
