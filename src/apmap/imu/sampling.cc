#include "apmap/imu/sampling.h"

#include <algorithm>
#include <cmath>

namespace apmap::imu {

SamplingStats ComputeSamplingStats(std::span<const double> t_s) {
  SamplingStats s;
  s.samples = t_s.size();
  if (t_s.size() < 2) return s;
  s.duration_s = t_s.back() - t_s.front();
  const double n_intervals = static_cast<double>(t_s.size() - 1);
  s.mean_period_s = s.duration_s / n_intervals;
  s.min_interval_s = t_s[1] - t_s[0];
  s.max_interval_s = s.min_interval_s;
  double sum2 = 0.0;
  for (std::size_t k = 1; k < t_s.size(); ++k) {
    const double d = t_s[k] - t_s[k - 1];
    if (d < 0.0) ++s.backwards;
    s.min_interval_s = std::min(s.min_interval_s, d);
    s.max_interval_s = std::max(s.max_interval_s, d);
    sum2 += (d - s.mean_period_s) * (d - s.mean_period_s);
  }
  s.jitter_s = std::sqrt(sum2 / n_intervals);
  for (std::size_t k = 1; k < t_s.size(); ++k) {
    if (t_s[k] - t_s[k - 1] > 3.0 * s.mean_period_s) ++s.gaps;
  }
  s.usable = s.duration_s > 0.0 && s.backwards == 0 && std::isfinite(s.duration_s);
  if (s.usable) s.mean_rate_hz = 1.0 / s.mean_period_s;
  return s;
}

}  // namespace apmap::imu
