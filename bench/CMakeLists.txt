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


# --- IMU: Allan deviation, simulator (issue 3) -----------------------------------------------


# --- server side: AP localisation (issue 4) --------------------------------------------------
apmap_add_benchmark(locate_benchmark SOURCES locate_benchmark.cc DEPS apmap::locate fmt::fmt)

