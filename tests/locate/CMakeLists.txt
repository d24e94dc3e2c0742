apmap_add_test(apmap_locate_tests
  SOURCES
    grid_estimator_test.cc
  DEPS apmap::locate)
