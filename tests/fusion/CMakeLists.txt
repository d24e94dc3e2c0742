apmap_add_test(apmap_fusion_tests
  SOURCES
    fused_navigator_test.cc
    floor_plan_matching_test.cc
  DEPS apmap::fusion apmap_nav_testing)
