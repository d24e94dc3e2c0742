apmap_add_test(apmap_imu_tests
  SOURCES
    reference_data.cc
    allan_test.cc
  DEPS apmap::imu)
