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

# Moved out of the CLI (issue 9): fit-pathloss's pairing and the heatmap normalisation (the
# --origin parser and locate's results as AP rows are in tests/formats).
apmap_add_test(apmap_locate_cli_parts_tests
  SOURCES
    path_loss_pairs_test.cc
  DEPS apmap::locate apmap::formats)

# The server's poisoning guard and moved-AP rule (issue 11): honest phones lose nothing, a
# shifted one is outvoted; ichnaea's blocklist in a local frame.
apmap_add_test(apmap_locate_consensus_tests
  SOURCES
    contributor_consensus_test.cc
    moved_ap_test.cc
  DEPS apmap::locate)
