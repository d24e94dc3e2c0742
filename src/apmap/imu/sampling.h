// Sampling statistics of event-based sensor timestamps (thesis §1.4.2: Android delivers events,
// not a fixed-rate stream). apmap's Allan deviation treats a log as uniformly sampled at its
// mean period (t_last − t_first)/(n − 1), as the thesis does (§4.2.1); these statistics say how
// far from uniform the log was, so a user can judge that choice.
#pragma once

#include <cstddef>
#include <span>

namespace apmap::imu {

struct SamplingStats {
  std::size_t samples = 0;
  double duration_s = 0.0;     // t_last − t_first
  double mean_period_s = 0.0;  // duration/(n − 1)
  double mean_rate_hz = 0.0;   // 1/mean_period
  double jitter_s = 0.0;       // standard deviation of the intervals
  double min_interval_s = 0.0;
  double max_interval_s = 0.0;
  std::size_t gaps = 0;       // intervals longer than 3 mean periods (dropped events)
  std::size_t backwards = 0;  // intervals < 0 (time going backwards)
  bool usable = false;        // ≥ 2 samples, duration > 0, nothing backwards
};

// Never throws; times in seconds, in the order the log lists them.
SamplingStats ComputeSamplingStats(std::span<const double> t_s);

}  // namespace apmap::imu
