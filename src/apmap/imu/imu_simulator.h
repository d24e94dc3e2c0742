// IMU error simulator (thesis §3.1 sensor model, §4.2.1 noise processes).
//
// Per axis, a measured sample is   s_i = K·s_true + b + N_i + R_i   (thesis §3.1)
// with scale factor K, constant bias b, white noise N_i ~ N(0, σ_wn²) and bias random walk
// R_i = R_{i−1} + n_i, n_i ~ N(0, σ_bi²), R_0 = 0. σ_wn and σ_bi are per-sample sigmas; convert
// Allan read-outs with noise_readout.h (σ_wn = RW/√δt, σ_bi = √(δt/t)·BI or K·√δt).
// The white-noise Allan deviation is σ_wn·√(δt/τ) and the random walk's is
// √(K²τ/3 + K²δt²/(6τ)) with K = σ_bi/√δt (README check 10; tests/imu/simulator_test.cc).
//
// Sampling: uniform at rate_hz, or event-based like Android (§1.4.2): each interval is the
// nominal period plus Gaussian jitter (clamped to ≥ 10 % of the period), and an event is
// dropped with probability drop_probability (the next one arrives a period later).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "apmap/imu/random.h"

namespace apmap::imu {

struct AxisErrors {
  double scale = 1.0;            // K, dimensionless, > 0
  double bias = 0.0;             // b, sensor unit (rad/s or m/s²)
  double white_sigma = 0.0;      // σ_wn per sample, sensor unit, ≥ 0
  double bias_step_sigma = 0.0;  // σ_bi per sample, sensor unit, ≥ 0
};

struct SensorErrors {
  std::array<AxisErrors, 3> axis;  // x, y, z
  // All noise sigmas multiplied by factor (scale/bias unchanged); thesis Fig. 4.2 uses 1/2000.
  SensorErrors ScaledNoise(double factor) const;
  static SensorErrors Perfect() { return SensorErrors{}; }
};

struct ImuErrorModel {
  SensorErrors gyro;   // rad/s
  SensorErrors accel;  // m/s²
};

struct SamplingModel {
  double rate_hz = 100.0;         // nominal rate, > 0
  double jitter_s = 0.0;          // std of each interval, ≥ 0 (0: uniform)
  double drop_probability = 0.0;  // in [0, 1)
};

// Stateful error generator for one 3-axis sensor; Apply() allocates nothing and never throws.
class SensorErrorGenerator {
 public:
  // Throws std::invalid_argument for negative sigmas or a non-positive scale.
  SensorErrorGenerator(const SensorErrors& errors, std::uint64_t seed);
  Eigen::Vector3d Apply(const Eigen::Vector3d& truth);
  const Eigen::Vector3d& bias_walk() const { return walk_; }

 private:
  SensorErrors errors_;
  Random rng_;
  Eigen::Vector3d walk_ = Eigen::Vector3d::Zero();
};

// Event times t_0 = 0, t_1, … of the sampling model; Next() never throws.
class SampleClock {
 public:
  // Throws std::invalid_argument for a bad model.
  SampleClock(const SamplingModel& model, std::uint64_t seed);
  double Next();  // the next event time (s)

 private:
  SamplingModel model_;
  Random rng_;
  double t_s_ = 0.0;
  bool started_ = false;
};

}  // namespace apmap::imu
