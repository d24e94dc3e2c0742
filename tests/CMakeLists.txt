# apmap_add_test(<name> SOURCES ... DEPS ...): a GoogleTest executable registered with CTest.
# Tests get APMAP_SHARED_DATA_DIR (real data, may be absent: skip with a message) and
# APMAP_TEST_DATA_DIR (fixtures committed under tests/data).
# apmap_add_test(<name> SOURCES ... DEPS ... [PREFIX <p>]): a GoogleTest binary, one CTest entry
# per test; PREFIX puts "<p>" before each test's name (e.g. "storage." so that
# `ctest -R storage` selects the storage tests).
function(apmap_add_test name)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main
    apmap_warnings apmap_sanitize)
  target_compile_definitions(${name} PRIVATE
    APMAP_SHARED_DATA_DIR="${APMAP_SHARED_DATA_DIR}"
    APMAP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  if(ARG_PREFIX)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${ARG_PREFIX}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# apmap_add_cli_test(<name> EXIT <code> [STDOUT <regex>] [STDERR <regex>] COMMAND <args...>):
# runs the apmap binary and checks exit status and output (tests/cli/check.sh).
function(apmap_add_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT;STDOUT;STDERR" "COMMAND" ${ARGN})
  if(NOT DEFINED ARG_STDOUT)
    set(ARG_STDOUT "")
  endif()
  if(NOT DEFINED ARG_STDERR)
    set(ARG_STDERR "")
  endif()
  add_test(NAME cli.${name}
    COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/check.sh "${ARG_EXIT}" "${ARG_STDOUT}" "${ARG_STDERR}"
            $<TARGET_FILE:apmap> ${ARG_COMMAND}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT
    "APMAP_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data;APMAP_SHARED_DATA_DIR=${APMAP_SHARED_DATA_DIR}")
endfunction()

# The layer rule of docs/architecture.md (includes point down only).
add_test(NAME layers.includes COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers)

# Test folders mirror src/apmap/<layer>, plus the CLI tests, the install consumer test and
# the Debian package test.
foreach(dir IN ITEMS core nav imu radio locate position fusion formats capi storage server web cli
    consumer package)
  add_subdirectory(${dir})
endforeach()
