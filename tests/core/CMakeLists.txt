apmap_add_test(apmap_core_tests
  SOURCES
    quaternion_test.cc
    least_squares_test.cc
  DEPS apmap::core)
