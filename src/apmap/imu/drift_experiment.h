// Monte Carlo INS drift experiment (thesis §4.2.2, Figures 4.1, 4.2 and 4.4).
//
// N runs (default 100) of a phone lying still, sampled at a fixed rate, with the error model's
// white noise and bias random walk (the thesis leaves out constant bias and scale factor,
// §4.2.1), integrated by the strapdown INS from the true initial state. Output: mean (and RMS)
// over runs of the horizontal+vertical position error |p − p_true| against time. Variants: a
// perfect gyroscope, a perfect accelerometer, all noise scaled by a factor (Fig. 4.2: 1/2000),
// and a foot-mounted INS with zero-velocity updates and optionally orientation fixes every
// zupt_period_s (Fig. 4.4).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "apmap/imu/imu_simulator.h"

namespace apmap::imu {

struct DriftExperimentSettings {
  int runs = 100;                // ≥ 1
  double duration_s = 30.0;      // > 0
  double rate_hz = 100.0;        // > 0 (the thesis' Table 4.1 sigmas assume 100 Hz)
  double output_period_s = 0.5;  // curve spacing, > 0
  ImuErrorModel errors;
  bool perfect_gyro = false;
  bool perfect_accel = false;
  double noise_scale = 1.0;      // ≥ 0
  double zupt_period_s = 0.0;    // 0: none; else zero-velocity update every period
  bool orientation_fix = false;  // with ZUPT: also reset the orientation to the truth
  double gravity_mps2 = 9.80665;
  std::uint64_t seed = 1;
};

struct DriftCurve {
  std::vector<double> t_s;
  std::vector<double> mean_drift_m;  // mean over runs of |p − p_true|
  std::vector<double> rms_drift_m;
  std::vector<double> mean_horizontal_m;  // mean of the xy part
};

// Throws std::invalid_argument for settings outside their ranges. progress, when set, is called
// after each run with the number of runs done.
DriftCurve RunDriftExperiment(const DriftExperimentSettings& settings,
                              const std::function<void(int)>& progress = {});

// Thesis Table 4.1 (§4.2.1) as an error model, converted to SI. The table prints gyroscope
// sigmas in deg/s; with deg_as_rad = true they are used as rad/s, which is what the thesis'
// Figure 4.1 drift magnitudes imply (docs/imu.md).
ImuErrorModel ThesisTable41Errors(bool deg_as_rad = false);

}  // namespace apmap::imu
