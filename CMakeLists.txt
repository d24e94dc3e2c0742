cmake_minimum_required(VERSION 3.25)
project(apmap VERSION 0.1.0 LANGUAGES C CXX)

# apmap: WiFi access-point localisation from smartphone sensors (Hansson & Tufvesson 2011).
# Layers (see ../shared/STYLE.md and docs/architecture.md); dependencies point down only:
#   core -> nav, imu, radio, locate -> position -> fusion -> formats -> capi/store/server -> apps/apmap

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APMAP_WERROR "Treat warnings as errors" ON)
option(APMAP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(APMAP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(APMAP_BUILD_TESTS "Build the test suite" ON)
option(APMAP_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(APMAP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real data sets (optional; tests skip with a message when absent)")

include(cmake/Warnings.cmake)
include(cmake/Library.cmake)
if(APMAP_FUZZ)
  # Coverage instrumentation for every library, so that libFuzzer sees inside the parsers (the
  # fuzz targets themselves add -fsanitize=fuzzer); sanitizers everywhere in the fuzz build.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
include(cmake/Dependencies.cmake)

# Layers in dependency order (docs/architecture.md).
foreach(layer IN ITEMS core nav imu radio locate position fusion formats capi storage server)
  add_subdirectory(src/apmap/${layer})
endforeach()
add_subdirectory(apps/apmap)
add_subdirectory(web)
include(cmake/Install.cmake)
include(cmake/Package.cmake)

if(APMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(APMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
