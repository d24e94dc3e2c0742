// A small, portable, seeded random source for the simulators: splitmix64 (Steele, Lea & Flood
// 2014) for uniform 64-bit words and the Marsaglia polar method for standard normal variates.
// Same seed → same stream on every platform (std::normal_distribution is not portable).
#pragma once

#include <cmath>
#include <cstdint>

namespace apmap::imu {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t NextU64() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Standard normal (mean 0, variance 1).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Seed of run `index` of an experiment seeded with `seed` (decorrelated streams).
inline std::uint64_t RunSeed(std::uint64_t seed, std::uint64_t index) {
  Random r(seed ^ (0xD1B54A32D192ED03ULL * (index + 1)));
  return r.NextU64();
}

}  // namespace apmap::imu
