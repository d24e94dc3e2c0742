apmap_add_library(locate
  SOURCES
    grid.cc
    rings.cc
    ring_kernel.cc
    grid_estimator.cc
    baselines.cc
    hygiene.cc
    joint_estimator.cc
    ap_locator.cc
    survey_simulator.cc
    ap_evaluation.cc
  DEPS apmap::radio apmap::core Ceres::ceres Threads::Threads)
# The kernel's loops call sqrt; without errno they vectorise (no other effect: inputs are ≥ 0).
set_source_files_properties(ring_kernel.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
