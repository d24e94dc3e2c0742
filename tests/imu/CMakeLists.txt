apmap_add_test(apmap_imu_tests
  SOURCES
    reference_data.cc
    allan_test.cc
    noise_readout_test.cc
    simulator_test.cc
    imu_formats_test.cc
  DEPS apmap::imu apmap::formats)
