apmap_add_library(position
  SOURCES
    ap_map.cc
    scan_likelihood.cc
    scan_likelihood_batch.cc
    scan_locator.cc
    scan_grouping.cc
    scan_evaluation.cc
    fingerprint_knn.cc
    wall_map.cc
    particle_filter.cc
    fused_walk.cc
  DEPS apmap::core)
# The batch kernel's loops vectorise only when sqrt need not set errno (its inputs are > 0) and
# comparisons/selects may be done unconditionally (as locate/ring_kernel.cc). Neither changes
# any result: IEEE arithmetic and rounding stay as they are.
set_source_files_properties(scan_likelihood_batch.cc PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
