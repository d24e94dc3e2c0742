apmap_add_library(nav
  SOURCES
    # --- step detection (branch steps) -------------------------------------------------------
    step_detector.cc
    # --- orientation, dead reckoning, navigator (branch nav) ---------------------------------
    gyro_bias.cc
    initial_attitude.cc
    orientation_tracker.cc
    step_length.cc
    error_model.cc
    dead_reckoning.cc
    pedestrian_tracker.cc
    trajectory_evaluation.cc
    navigator.cc
    replay.cc
    walk_evaluation.cc
    step_length_fit.cc
    # --- AHRS, heading sources, pinning to waypoints (issue 10) -------------------------------
    ahrs.cc
    map_rotation.cc
    waypoint_pinning.cc
    step_length_calibration.cc
  DEPS apmap::core)
