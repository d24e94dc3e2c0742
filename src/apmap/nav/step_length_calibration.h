// The step-length model fitted per person/device (the third model next to the constant 0.7 m
// and Weinberg with the default K, step_length.h): the scale of the chosen model — the constant
// L of kConstant or the K of kWeinberg — calibrated so that the summed step lengths of a
// device's survey walks equal their ground-truth path lengths,
//   s* = Σ_walks D_truth / Σ_walks Σ_steps l(1),
// with D_truth the length of the truth polyline and l(1) the model's step length at scale 1
// (constant: 1 m per step; Weinberg: (a_max − a_min)^¼), summed over the steps between the first
// and the last truth time. A closed-form ratio (least squares of the path lengths weighted by
// length), so it needs one replay per walk, unlike FitConstantStepLength (step_length_fit.h),
// which searches the median position error. A truth polyline cuts corners, so s* is a slight
// underestimate on curved paths. Walks are grouped by device (RecordedWalk::device; walks with
// an empty device form one group). Weinberg's clamp is relaxed to [0.01, 100] m while fitting
// (at K = 1 a typical swing of 6 m/s² gives 1.57, above the 1.5 m clamp).
#pragma once

#include <string>
#include <vector>

#include "apmap/nav/navigator.h"
#include "apmap/nav/walk_evaluation.h"

namespace apmap::nav {

struct StepScaleSums {
  double truth_length_m = 0.0;  // Σ D_truth
  double model_length_m = 0.0;  // Σ l(1)
};

// One walk's sums under settings (whose step-length model is kept, its scale set to 1).
StepScaleSums StepScaleSumsOf(const RecordedWalk& walk, NavigatorSettings settings);

// s* from sums; NaN when model_length_m is 0.
double StepScale(const StepScaleSums& sums);

// For every walk, s* from the other walks of the same device (all other walks when the device
// has no other walk; NaN when there is no other walk at all).
std::vector<double> LeaveOneOutStepScales(const std::vector<RecordedWalk>& walks,
                                          const NavigatorSettings& settings);

// settings with its model's scale set to s (constant_m or weinberg_k).
NavigatorSettings WithStepScale(NavigatorSettings settings, double scale);

}  // namespace apmap::nav
