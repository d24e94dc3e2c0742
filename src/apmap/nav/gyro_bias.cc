#include "apmap/nav/gyro_bias.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apmap::nav {

namespace {
void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("GyroBiasSettings: ") + what);
}
}  // namespace

void GyroBiasSettings::Validate() const {
  Require(std::isfinite(fixed_duration_s) && fixed_duration_s > 0.0,
          "fixed_duration_s must be > 0");
  Require(std::isfinite(block_s) && block_s > 0.0 && block_s <= 10.0, "block_s must be in (0, 10]");
  Require(std::isfinite(gyro_std_max_radps) && gyro_std_max_radps > 0.0,
          "gyro_std_max_radps must be > 0");
  Require(std::isfinite(accel_std_max_mps2) && accel_std_max_mps2 > 0.0,
          "accel_std_max_mps2 must be > 0");
  Require(std::isfinite(max_search_s) && max_search_s > 0.0, "max_search_s must be > 0");
}

GyroBiasEstimator::GyroBiasEstimator(const GyroBiasSettings& settings) : settings_(settings) {
  settings_.Validate();
  Reset();
}

void GyroBiasEstimator::Reset() {
  started_ = false;
  done_ = settings_.mode == GyroBiasSettings::Mode::kOff;
  found_ = false;
  t_first_s_ = 0.0;
  block_start_s_ = 0.0;
  block_ = Block{};
  still_n_ = 0;
  still_sum_.setZero();
  bias_.setZero();
  still_duration_s_ = 0.0;
  still_end_t_s_ = 0.0;
}

void GyroBiasEstimator::CloseBlock(double t_end_s) {
  bool still = block_.gyro_n >= 2;
  if (settings_.mode == GyroBiasSettings::Mode::kAutoDetect && still) {
    const double n = static_cast<double>(block_.gyro_n);
    const Eigen::Vector3d mean = block_.gyro_sum / n;
    const Eigen::Vector3d var = (block_.gyro_sum_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
    const double gyro_var_max = settings_.gyro_std_max_radps * settings_.gyro_std_max_radps;
    still = var.maxCoeff() < gyro_var_max;
    if (still && block_.accel_n >= 2) {
      const double na = static_cast<double>(block_.accel_n);
      const double mean_a = block_.accel_sum / na;
      const double var_a = std::max(0.0, block_.accel_sum_sq / na - mean_a * mean_a);
      still = var_a < settings_.accel_std_max_mps2 * settings_.accel_std_max_mps2;
    }
  }
  if (!still) {
    done_ = true;
    return;
  }
  still_n_ += block_.gyro_n;
  still_sum_ += block_.gyro_sum;
  bias_ = still_sum_ / static_cast<double>(still_n_);
  found_ = true;
  still_end_t_s_ = t_end_s;
  still_duration_s_ = t_end_s - t_first_s_;
  block_ = Block{};
  block_start_s_ = t_end_s;
}

void GyroBiasEstimator::Advance(double t_s) {
  if (!started_) {
    started_ = true;
    t_first_s_ = t_s;
    block_start_s_ = t_s;
    return;
  }
  if (settings_.mode == GyroBiasSettings::Mode::kFixedDuration) {
    if (t_s - t_first_s_ >= settings_.fixed_duration_s) {
      CloseBlock(t_first_s_ + settings_.fixed_duration_s);
      done_ = true;
    }
    return;
  }
  if (t_s - t_first_s_ > settings_.max_search_s) {
    done_ = true;
    return;
  }
  while (!done_ && t_s - block_start_s_ >= settings_.block_s) {
    CloseBlock(block_start_s_ + settings_.block_s);
  }
}

void GyroBiasEstimator::AddGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps) {
  if (done_ || !std::isfinite(t_s) || !omega_body_radps.allFinite()) return;
  Advance(t_s);
  if (done_) return;
  block_.gyro_n += 1;
  block_.gyro_sum += omega_body_radps;
  block_.gyro_sum_sq += omega_body_radps.cwiseProduct(omega_body_radps);
}

void GyroBiasEstimator::AddAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  if (done_ || !std::isfinite(t_s) || !accel_body_mps2.allFinite()) return;
  Advance(t_s);
  if (done_) return;
  const double m = accel_body_mps2.norm();
  block_.accel_n += 1;
  block_.accel_sum += m;
  block_.accel_sum_sq += m * m;
}

}  // namespace apmap::nav
