# apmap_add_benchmark(<name> SOURCES ... DEPS ...): a Google Benchmark program; `make bench`
# runs them all and writes JSON next to the build (see docs/performance.md).
function(apmap_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark apmap_warnings)
  set_property(GLOBAL APPEND PROPERTY APMAP_BENCHMARKS ${name})
endfunction()

# Benchmarks (one per component).

# --- phone side: parsing, step detection, streaming navigator (issue 2) ----------------------
apmap_add_benchmark(step_benchmark SOURCES step_benchmark.cc DEPS apmap::nav)
# Streaming navigator: StepDetector + orientation + dead reckoning (branch nav).
apmap_add_benchmark(nav_benchmark SOURCES nav_benchmark.cc DEPS apmap::nav)
# AHRS update per sample triple (issue 10).
apmap_add_benchmark(ahrs_benchmark SOURCES ahrs_benchmark.cc DEPS apmap::nav)
apmap_add_benchmark(formats_benchmark SOURCES ${PROJECT_SOURCE_DIR}/bench/formats_benchmark.cc
  DEPS apmap::formats)
target_compile_definitions(formats_benchmark PRIVATE
  APMAP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")


# --- IMU: Allan deviation, simulator (issue 3) -----------------------------------------------
apmap_add_benchmark(imu_benchmark SOURCES imu_benchmark.cc DEPS apmap::imu apmap::formats fmt::fmt)


# --- server side: AP localisation (issue 4) --------------------------------------------------
apmap_add_benchmark(locate_benchmark SOURCES locate_benchmark.cc DEPS apmap::locate fmt::fmt)

# The default joint method on many small APs ("mall").
apmap_add_benchmark(joint_benchmark SOURCES joint_benchmark.cc DEPS apmap::locate fmt::fmt)

# --- positioning with the AP map (issue 10) ---------------------------------------------------
apmap_add_benchmark(position_benchmark SOURCES position_benchmark.cc DEPS apmap::position fmt::fmt)

# --- the crowdsourcing server (issue 11): HTTP ingest vs raw SQLite, geolocate p99 -----------
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_BENCH REQUIRED IMPORTED_TARGET cpp-httplib)
apmap_add_benchmark(server_benchmark SOURCES server_benchmark.cc
  DEPS apmap::server apmap::storage apmap::locate PkgConfig::HTTPLIB_BENCH SQLite::SQLite3)
apmap_add_benchmark(particle_filter_benchmark SOURCES particle_filter_benchmark.cc
  DEPS apmap::position fmt::fmt)
