apmap_add_library(position
  SOURCES
    ap_map.cc
    scan_likelihood.cc
    scan_locator.cc
    scan_grouping.cc
    scan_evaluation.cc
  DEPS apmap::core)
