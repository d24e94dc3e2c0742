apmap_add_library(locate
  SOURCES
    reading.cc
    reading_buffer.cc
    grid.cc
    rings.cc
    ring_kernel.cc
    grid_estimator.cc
    baselines.cc
    hygiene.cc
    joint_model.cc
    dual_band.cc
    joint_estimator.cc
    field_estimator.cc
    geometric_median.cc
    field_method.cc
    scan_coverage.cc
    method.cc
    bssid_readings.cc
    locate_jobs.cc
    shared_position_test.cc
    site_prior.cc
    ap_locator.cc
    survey_simulator.cc
    ap_evaluation.cc
    method_comparison.cc
    incremental_grid.cc
    path_loss_pairs.cc
    contributor_consensus.cc
    moved_ap.cc
    grid_normalisation.cc
  DEPS apmap::radio apmap::core Ceres::ceres Threads::Threads)
# The kernel's loops vectorise only when sqrt need not set errno (its inputs are ≥ 0) and
# comparisons/selects may be done unconditionally (no FP exceptions are relied on anywhere).
# Neither changes any result: IEEE arithmetic and rounding stay as they are.
set_source_files_properties(ring_kernel.cc PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
