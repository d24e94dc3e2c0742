apmap_add_test(apmap_locate_tests
  SOURCES
    grid_estimator_test.cc
    joint_estimator_test.cc
    baselines_hygiene_test.cc
    ap_locator_test.cc
    uncertainty_test.cc
  DEPS apmap::locate)
