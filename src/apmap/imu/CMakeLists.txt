apmap_add_library(imu
  SOURCES
    allan.cc
    chi_squared.cc
    noise_readout.cc
    sampling.cc
    calibration.cc
    imu_simulator.cc
    scenario.cc
    strapdown.cc
    imu_log_simulation.cc
    drift_experiment.cc
    drift_curve_at.cc
    still_window.cc
  DEPS apmap::core)
