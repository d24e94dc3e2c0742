apmap_add_test(apmap_position_tests
  SOURCES
    ap_map_test.cc
    scan_locator_test.cc
    scan_likelihood_test.cc
    scan_likelihood_batch_test.cc
    scan_grouping_test.cc
    scan_evaluation_test.cc
    fingerprint_knn_test.cc
    particle_filter_test.cc
  DEPS apmap::position)
# Own binary: alloc_counter.cc replaces the global operator new to count allocations.
apmap_add_test(apmap_position_alloc_tests
  SOURCES
    scan_locator_alloc_test.cc
    ${PROJECT_SOURCE_DIR}/tests/alloc_counter.cc
  DEPS apmap::position)
