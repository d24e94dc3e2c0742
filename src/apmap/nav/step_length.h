// Step length models (thesis §6.5, §8.1).
//
//   kConstant (thesis):  l_s = constant_m      (thesis: 0.9 m; default here 0.7 m, see below)
//   kWeinberg:           l_s = K · (a_max − a_min)^(1/4)
// with a_max, a_min the maximum and minimum of the low-passed acceleration magnitude since the
// previous step (StepEvent::magnitude_max_mps2 / magnitude_min_mps2), in m/s². Source of the
// model: H. Weinberg, "Using the ADXL202 in pedometer and personal navigation applications",
// Analog Devices AN-602, 2002. K (m·(m/s²)^(−1/4)) depends on the person and on how the
// magnitude was filtered, so it must be calibrated per user when a reference distance is
// known. Default 0.45: the best single K on the MS ILC site 2 F4 walks is 0.43–0.45
// (docs/accuracy.md), i.e. a typical low-passed swing a_max − a_min of ~6 m/s² maps to the
// 0.7 m of the constant default. This K was read off one data set, which is why the
// constant model, needing no calibration, stays the default.
//
// Constant default 0.7 m instead of the thesis' 0.9 m: the step length of adult walking is
// about 0.41–0.42 × body height (a common anthropometric rule), i.e. 0.67–0.74 m for 1.63–
// 1.76 m tall adults; 0.9 m is the step of a tall person walking fast. On the MS ILC walks
// the waypoint path length per detected step is 0.7–0.8 m (docs/accuracy.md).
// The result is clamped to [min_m, max_m] so a spurious swing cannot make a 3 m step.
#pragma once

#include "apmap/nav/step_detector.h"

namespace apmap::nav {

struct StepLengthSettings {
  enum class Model { kConstant, kWeinberg };
  Model model = Model::kConstant;
  double constant_m = 0.7;   // kConstant: step length, m, in (0, 3]
  double weinberg_k = 0.45;  // kWeinberg: K, m/(m/s²)^¼, in (0, 5]
  double min_m = 0.2;        // kWeinberg clamp, m, > 0
  double max_m = 1.5;        // kWeinberg clamp, m, ≥ min_m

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
