// Gyroscope bias from a still period at the start of a walk (thesis §8.2: "letting the phone
// idle on its back for a short time before navigation started").
//
// The samples are cut into consecutive blocks of `block_s`. A block is still when the
// per-axis standard deviation of the gyroscope is below `gyro_std_max_radps` on every axis
// and the standard deviation of |a| is below `accel_std_max_mps2`. The still period is the
// run of still blocks from the first sample; it ends at the first moving block (or, in
// kFixedDuration mode, after `fixed_duration_s` whatever the motion). The bias is the mean
// gyroscope output over the still period: b = (1/N) Σ ω_i, and the corrected rate is ω − b.
//
// Android's TYPE_GYROSCOPE is usually already bias-compensated by the OS, and many real
// walks (MS ILC) start walking at once: then no block is still, the bias stays 0 and
// `found()` is false. A partial block at the end of the still period is discarded
// (conservative: a block that might contain the start of motion never enters the mean).
//
// Streaming, allocation-free; AddGyroscope/AddAccelerometer never throw.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace apmap::nav {

struct GyroBiasSettings {
  enum class Mode {
    kOff,            // bias fixed at 0 (the OS already compensates it)
    kAutoDetect,     // still period detected from the variance thresholds below
    kFixedDuration,  // the first fixed_duration_s are declared still (thesis procedure)
  };
  Mode mode = Mode::kAutoDetect;
  // kFixedDuration: length of the declared still period, s, > 0.
  double fixed_duration_s = 2.0;
  // kAutoDetect: block length, s, in (0, 10]. 0.5 s holds ~50 samples at 100 Hz, enough
  // for a standard deviation, and is shorter than one stride so walking cannot look still.
  double block_s = 0.5;
  // kAutoDetect: still when every gyroscope axis has std below this, rad/s, > 0. 0.02 rad/s
  // (1.1 °/s) is ~4× the white noise of phone gyroscopes at 100 Hz (thesis §3.2.3 measures
  // ~0.005 rad/s) and ~20× below the rates of walking with a phone in hand (≥ 0.3 rad/s).
  double gyro_std_max_radps = 0.02;
  // kAutoDetect: still when std(|a|) is below this, m/s², > 0. Phone accelerometer noise is
  // ~0.01–0.05 m/s² (thesis §3.2.2); a walking step moves |a| by 1–5 m/s².
  double accel_std_max_mps2 = 0.15;
  // The still period must start within this many seconds of the first sample and search
  // stops after it: a bias is only learnt at the start of a walk. s, > 0.
  double max_search_s = 30.0;

  // Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

class GyroBiasEstimator {
 public:
  explicit GyroBiasEstimator(const GyroBiasSettings& settings = {});

  // Samples of each sensor in time order (t_s in s); the two streams may interleave freely.
  void AddGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps);
  void AddAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2);

  // Current bias estimate (rad/s, body frame); 0 until a still block has been accepted.
  const Eigen::Vector3d& bias_radps() const { return bias_; }
  // True once at least one still block entered the estimate.
  bool found() const { return found_; }
  // True while the estimator still accepts samples (the still period has not ended).
  bool searching() const { return !done_; }
  // Still period accepted so far (s) and its end time (s, NaN-free: 0 when none).
  double still_duration_s() const { return still_duration_s_; }
  double still_end_t_s() const { return still_end_t_s_; }

  void Reset();

 private:
  struct Block {
    std::int64_t gyro_n = 0;
    Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_sum_sq = Eigen::Vector3d::Zero();
    std::int64_t accel_n = 0;
    double accel_sum = 0.0;
    double accel_sum_sq = 0.0;
  };
  void Advance(double t_s);
  void CloseBlock(double t_end_s);

  GyroBiasSettings settings_;
  bool started_ = false;
  bool done_ = false;
  bool found_ = false;
  double t_first_s_ = 0.0;
  double block_start_s_ = 0.0;
  Block block_;
  std::int64_t still_n_ = 0;
  Eigen::Vector3d still_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  double still_duration_s_ = 0.0;
  double still_end_t_s_ = 0.0;
};

}  // namespace apmap::nav
