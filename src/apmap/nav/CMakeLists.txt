apmap_add_library(nav
  SOURCES
    # --- orientation, dead reckoning, navigator (nav helper) ------------------------------
    gyro_bias.cc
    initial_attitude.cc
    orientation_tracker.cc
    step_length.cc
    error_model.cc
    dead_reckoning.cc
    pedestrian_tracker.cc
    trajectory_evaluation.cc
  DEPS apmap::core)
