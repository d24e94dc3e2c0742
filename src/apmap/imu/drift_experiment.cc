#include "apmap/imu/drift_experiment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apmap/core/units.h"
#include "apmap/imu/random.h"
#include "apmap/imu/strapdown.h"

namespace apmap::imu {

DriftCurve RunDriftExperiment(const DriftExperimentSettings& s,
                              const std::function<void(int)>& progress) {
  if (s.runs < 1 || !(s.duration_s > 0.0) || !(s.rate_hz > 0.0) || !(s.output_period_s > 0.0) ||
      !(s.noise_scale >= 0.0) || !(s.zupt_period_s >= 0.0) || !(s.gravity_mps2 > 0.0) ||
      s.duration_s * s.rate_hz > 1e9) {
    throw std::invalid_argument("drift experiment settings out of range");
  }
  const double dt = 1.0 / s.rate_hz;
  const auto steps = static_cast<long>(std::llround(s.duration_s * s.rate_hz));
  const auto output_every = std::max<long>(1, std::lround(s.output_period_s * s.rate_hz));
  const long zupt_every =
      s.zupt_period_s > 0.0 ? std::max<long>(1, std::lround(s.zupt_period_s * s.rate_hz)) : 0;
  SensorErrors gyro_errors = s.perfect_gyro ? SensorErrors::Perfect() : s.errors.gyro;
  SensorErrors accel_errors = s.perfect_accel ? SensorErrors::Perfect() : s.errors.accel;
  gyro_errors = gyro_errors.ScaledNoise(s.noise_scale);
  accel_errors = accel_errors.ScaledNoise(s.noise_scale);
  DriftCurve curve;
  for (long k = output_every; k <= steps; k += output_every) {
    curve.t_s.push_back(static_cast<double>(k) * dt);
  }
  curve.mean_drift_m.assign(curve.t_s.size(), 0.0);
  curve.rms_drift_m.assign(curve.t_s.size(), 0.0);
  curve.mean_horizontal_m.assign(curve.t_s.size(), 0.0);
  const Quaternion q_true = Quaternion::Identity();  // lying flat, screen up
  const Vector3 f_true(0.0, 0.0, s.gravity_mps2);
  for (int run = 0; run < s.runs; ++run) {
    const auto index = static_cast<std::uint64_t>(run);
    SensorErrorGenerator gyro(gyro_errors, RunSeed(s.seed, 2 * index));
    SensorErrorGenerator accel(accel_errors, RunSeed(s.seed, 2 * index + 1));
    StrapdownState initial;
    initial.q_world_body = q_true;
    Strapdown ins(initial, s.gravity_mps2);
    std::size_t out = 0;
    for (long k = 1; k <= steps; ++k) {
      ins.Update(gyro.Apply(Vector3::Zero()), accel.Apply(f_true), dt);
      if (zupt_every > 0 && k % zupt_every == 0) {
        ins.ZeroVelocity();
        if (s.orientation_fix) ins.SetOrientation(q_true);
      }
      if (k % output_every == 0 && out < curve.t_s.size()) {
        const Vector3& p = ins.state().p_world;
        curve.mean_drift_m[out] += p.norm();
        curve.rms_drift_m[out] += p.squaredNorm();
        curve.mean_horizontal_m[out] += p.head<2>().norm();
        ++out;
      }
    }
    if (progress) progress(run + 1);
  }
  const double n = static_cast<double>(s.runs);
  for (std::size_t k = 0; k < curve.t_s.size(); ++k) {
    curve.mean_drift_m[k] /= n;
    curve.mean_horizontal_m[k] /= n;
    curve.rms_drift_m[k] = std::sqrt(curve.rms_drift_m[k] / n);
  }
  return curve;
}

ImuErrorModel ThesisTable41Errors(bool deg_as_rad) {
  ImuErrorModel m;
  const double gyro_unit = deg_as_rad ? 1.0 : DegToRad(1.0);
  const double gyro_wn[3] = {0.185, 0.191, 0.224};
  const double gyro_bi[3] = {0.288e-4, 0.535e-4, 0.389e-4};
  const double accel_wn[3] = {0.057, 0.097, 0.090};
  const double accel_bi[3] = {0.042e-4, 2.052e-4, 0.250e-4};
  for (std::size_t a = 0; a < 3; ++a) {
    m.gyro.axis[a].white_sigma = gyro_wn[a] * gyro_unit;
    m.gyro.axis[a].bias_step_sigma = gyro_bi[a] * gyro_unit;
    m.accel.axis[a].white_sigma = accel_wn[a];
    m.accel.axis[a].bias_step_sigma = accel_bi[a];
  }
  return m;
}

}  // namespace apmap::imu
