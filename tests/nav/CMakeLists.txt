# --- step detection (branch steps) -----------------------------------------------------------
apmap_add_test(apmap_nav_step_tests
  SOURCES
    step_detector_test.cc
  DEPS apmap::nav)
# Real Oxford walks (skips without ../shared/data). oxford_walks.h is a temporary local reader
# over apmap::formats text parsing, until the formats layer reads the Oxford CSVs.
apmap_add_test(apmap_nav_step_oxford_tests
  SOURCES
    step_detector_oxford_test.cc
  DEPS apmap::nav apmap::formats)
# --- end step detection ----------------------------------------------------------------------
