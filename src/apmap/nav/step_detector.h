// Step detection from the accelerometer (thesis §6).
//
//   m(t)  = |a(t)|                              magnitude of specific force, m/s²
//   y(i)  = LowPass(Resample(m, f_s))(i)       f_s = 20 Hz, 4th-order Butterworth, f_c = 2 Hz
//   y'(i) = (y(i) − y(i−1)) / (t(i) − t(i−1))  (m/s²)/s
//   step at i  ⇔  y'(i−1) − T > 0  and  y'(i) − T < 0          (§6.4)
//
// Streaming: samples are pushed in time order, step events come out as soon as they are known.
// Allocation-free per sample. Options beyond the thesis (all off in ThesisSettings()) are
// documented on StepDetectorSettings.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace apmap::nav {

struct StepDetectorSettings;  // defined with its defaults by the step-detection component

struct StepEvent {
  double t_s = 0.0;                 // time of sample i on the resampled grid
  std::int64_t index = 0;           // i, index on the resampled grid (0 = first grid sample)
  double magnitude_max_mps2 = 0.0;  // max of y since the previous step (Weinberg a_max)
  double magnitude_min_mps2 = 0.0;  // min of y since the previous step (Weinberg a_min)
};

}  // namespace apmap::nav
