#include "apmap/imu/imu_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apmap::imu {

SensorErrors SensorErrors::ScaledNoise(double factor) const {
  SensorErrors out = *this;
  for (AxisErrors& a : out.axis) {
    a.white_sigma *= factor;
    a.bias_step_sigma *= factor;
  }
  return out;
}

SensorErrorGenerator::SensorErrorGenerator(const SensorErrors& errors, std::uint64_t seed)
    : errors_(errors), rng_(seed) {
  for (const AxisErrors& a : errors.axis) {
    if (!(a.scale > 0.0) || !(a.white_sigma >= 0.0) || !(a.bias_step_sigma >= 0.0) ||
        !std::isfinite(a.bias)) {
      throw std::invalid_argument("sensor errors: scale must be > 0 and sigmas ≥ 0");
    }
  }
}

Eigen::Vector3d SensorErrorGenerator::Apply(const Eigen::Vector3d& truth) {
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    const AxisErrors& a = errors_.axis[static_cast<std::size_t>(k)];
    const double white = a.white_sigma > 0.0 ? a.white_sigma * rng_.Gaussian() : 0.0;
    out[k] = a.scale * truth[k] + a.bias + white + walk_[k];
    if (a.bias_step_sigma > 0.0) walk_[k] += a.bias_step_sigma * rng_.Gaussian();
  }
  return out;
}

SampleClock::SampleClock(const SamplingModel& model, std::uint64_t seed)
    : model_(model), rng_(seed) {
  if (!(model.rate_hz > 0.0) || !(model.jitter_s >= 0.0) || !(model.drop_probability >= 0.0) ||
      !(model.drop_probability < 1.0)) {
    throw std::invalid_argument("sampling: rate must be > 0, jitter ≥ 0, drop in [0, 1)");
  }
}

double SampleClock::Next() {
  if (!started_) {
    started_ = true;
    return t_s_;
  }
  const double period = 1.0 / model_.rate_hz;
  do {
    double dt = period;
    if (model_.jitter_s > 0.0)
      dt = std::max(0.1 * period, period + model_.jitter_s * rng_.Gaussian());
    t_s_ += dt;
  } while (model_.drop_probability > 0.0 && rng_.Uniform() < model_.drop_probability);
  return t_s_;
}

}  // namespace apmap::imu
