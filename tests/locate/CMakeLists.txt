apmap_add_test(apmap_locate_tests
  SOURCES
    grid_estimator_test.cc
    grid_threads_test.cc
    joint_estimator_test.cc
    baselines_hygiene_test.cc
    dual_band_test.cc
    ap_locator_test.cc
    scan_coverage_test.cc
    uncertainty_test.cc
  DEPS apmap::locate)

# `apmap eval`'s comparison and pooling (issue 8).
apmap_add_test(apmap_locate_comparison_tests
  SOURCES
    method_comparison_test.cc
  DEPS apmap::locate)

# The default method (issue 8), with a real excerpt (tests/data/locate/uji_geo_excerpt).
apmap_add_test(apmap_locate_field_tests
  SOURCES
    field_method_test.cc
  DEPS apmap::locate apmap::formats)

apmap_add_test(apmap_locate_real_data_tests
  SOURCES
    real_data_test.cc
    dual_band_real_data_test.cc
  DEPS apmap::locate apmap::formats)
