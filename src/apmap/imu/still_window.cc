#include "apmap/imu/still_window.h"

#include <cstddef>

namespace apmap::imu {

std::span<const Vec3Sample> StillWindow(std::span<const Vec3Sample> samples, double still_s) {
  std::size_t n = 0;
  while (n < samples.size() && samples[n].t_s - samples.front().t_s <= still_s) ++n;
  return samples.first(n);
}

}  // namespace apmap::imu
