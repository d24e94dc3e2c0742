# --- step detection (branch steps) -----------------------------------------------------------
apmap_add_test(apmap_nav_step_tests
  SOURCES
    step_detector_test.cc
  DEPS apmap::nav)
# Own binary: alloc_counter.cc replaces the global operator new to count allocations.
apmap_add_test(apmap_nav_step_alloc_tests
  SOURCES
    step_detector_alloc_test.cc
    ${PROJECT_SOURCE_DIR}/tests/alloc_counter.cc
  DEPS apmap::nav)
# Real Oxford walks (skips without ../shared/data): validation walks through the formats layer;
# oxford_walks.h reads only the optimisation walks' undocumented two-CSV folder layout.
apmap_add_test(apmap_nav_step_oxford_tests
  SOURCES
    step_detector_oxford_test.cc
  DEPS apmap::nav apmap::formats)
# Parameter sweep on the Oxford walks for docs/steps.md (a tool, not registered with CTest).
add_executable(step_detector_sweep step_detector_sweep.cc)
target_include_directories(step_detector_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(step_detector_sweep PRIVATE apmap::nav apmap::formats apmap_warnings
  apmap_sanitize)
target_compile_definitions(step_detector_sweep PRIVATE
  APMAP_SHARED_DATA_DIR="${APMAP_SHARED_DATA_DIR}")
# --- end step detection ----------------------------------------------------------------------

# --- orientation, dead reckoning, navigator, evaluation (branch nav) ------------------------
add_library(apmap_nav_testing STATIC synthetic_walk.cc)
target_include_directories(apmap_nav_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apmap_nav_testing PUBLIC apmap::core PRIVATE apmap_warnings)

apmap_add_test(apmap_nav_tests
  SOURCES
    gyro_bias_test.cc
    initial_attitude_test.cc
    orientation_tracker_test.cc
    dead_reckoning_test.cc
    pedestrian_tracker_test.cc
    trajectory_evaluation_test.cc
    navigator_test.cc
  DEPS apmap::nav apmap_nav_testing)
# Real MS ILC walks (skips without ../shared/data).
apmap_add_test(apmap_nav_msilc_tests
  SOURCES
    msilc_eval_test.cc
  DEPS apmap::nav apmap::formats)
# --- end navigation --------------------------------------------------------------------------

# Walks against their truth, pooled errors and the step-length fit (issue 9: out of the CLI).
apmap_add_test(apmap_nav_walk_tests
  SOURCES
    walk_evaluation_test.cc
  DEPS apmap::nav apmap_nav_testing)

# AHRS, heading sources, map rotation, waypoint pinning, per-device step length (issue 10).
apmap_add_test(apmap_nav_heading_tests
  SOURCES
    ahrs_test.cc
    heading_source_test.cc
    waypoint_pinning_test.cc
    step_length_calibration_test.cc
  DEPS apmap::nav apmap::imu apmap_nav_testing)
