// Step length models (thesis §6.5, §8.1).
//
//   kConstant (thesis):  l_s = constant_m                       (thesis: 0.9 m)
//   kWeinberg:           l_s = K · (a_max − a_min)^(1/4)
// with a_max, a_min the maximum and minimum of the low-passed acceleration magnitude since the
// previous step (StepEvent::magnitude_max_mps2 / magnitude_min_mps2), in m/s². Source of the
// model: H. Weinberg, "Using the ADXL202 in pedometer and personal navigation applications",
// Analog Devices AN-602, 2002. K (m·(m/s²)^(−1/4)) depends on the person and on how the
// magnitude was filtered; the default 0.5 is chosen so that a typical low-passed swing of
// 3–5 m/s² (2 Hz Butterworth on walking data) gives 0.66–0.75 m, an average adult step.
// Calibrate K per user when a reference distance is available.
// The result is clamped to [min_m, max_m] so a spurious swing cannot make a 3 m step.
#pragma once

#include "apmap/nav/step_detector.h"

namespace apmap::nav {

struct StepLengthSettings {
  enum class Model { kConstant, kWeinberg };
  Model model = Model::kConstant;
  double constant_m = 0.9;  // kConstant: step length, m, in (0, 3]
  double weinberg_k = 0.5;  // kWeinberg: K, m/(m/s²)^¼, in (0, 5]
  double min_m = 0.2;       // kWeinberg clamp, m, > 0
  double max_m = 1.5;       // kWeinberg clamp, m, ≥ min_m

  static StepLengthSettings Thesis();  // constant 0.9 m
  void Validate() const;               // throws std::invalid_argument
};

class StepLengthModel {
 public:
  explicit StepLengthModel(const StepLengthSettings& settings = {});
  // Never throws; a non-finite or negative swing gives the clamped minimum (Weinberg).
  double LengthM(const StepEvent& step) const;
  const StepLengthSettings& settings() const { return settings_; }

 private:
  StepLengthSettings settings_;
};

}  // namespace apmap::nav
