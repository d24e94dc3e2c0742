apmap_add_test(apmap_core_tests
  SOURCES
    quaternion_test.cc
    least_squares_test.cc
    statistics_test.cc
  DEPS apmap::core)

# --- signal processing: resampling, Butterworth low-pass (step detection, issue 2) ----------
apmap_add_test(apmap_core_signal_tests
  SOURCES
    resampler_test.cc
    butterworth_test.cc
  DEPS apmap::core)

# Golden-section search (eval-track's step-length fit, issue 9).
apmap_add_test(apmap_core_search_tests
  SOURCES
    golden_section_test.cc
  DEPS apmap::core)
# The one thread pool (core/parallel_for.h).
apmap_add_test(apmap_core_parallel_tests
  SOURCES
    parallel_for_test.cc
  DEPS apmap::core Threads::Threads)
