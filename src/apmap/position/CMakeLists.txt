apmap_add_library(position
  SOURCES
    ap_map.cc
    scan_likelihood.cc
    scan_locator.cc
    scan_grouping.cc
    scan_evaluation.cc
    fingerprint_knn.cc
    wall_map.cc
    particle_filter.cc
    fused_walk.cc
  DEPS apmap::core)
