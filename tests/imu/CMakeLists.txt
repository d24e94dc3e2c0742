apmap_add_test(apmap_imu_tests
  SOURCES
    reference_data.cc
    allan_test.cc
    noise_readout_test.cc
    simulator_test.cc
    imu_formats_test.cc
  DEPS apmap::imu apmap::formats)

# Moved out of the CLI (issue 9): still window, drift read-out, `allan`'s input, imu.yaml mapping.
apmap_add_test(apmap_imu_cli_parts_tests
  SOURCES
    still_window_test.cc
    imu_rate_input_test.cc
    imu_yaml_mapping_test.cc
  DEPS apmap::imu apmap::formats)
