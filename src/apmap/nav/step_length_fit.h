// The one constant step length for a set of recorded walks that minimises the median position
// error over all their truth points (a calibration that `apmap eval-track --fit-step-length`
// reports, not a default; thesis §6.5 uses 0.9 m).
//
//   L* = argmin_{L ∈ [min, max]} median_j ε_j(L)
//
// with ε_j(L) the errors of EvaluateWalks (walk_evaluation.h) under the constant step length L,
// found by golden-section search (core/golden_section.h). The median is piecewise smooth in L
// and, on the MS ILC walks, unimodal on [0.4, 1.2] m; the search finds a local minimum otherwise.
#pragma once

#include <functional>
#include <vector>

#include "apmap/nav/navigator.h"
#include "apmap/nav/walk_evaluation.h"

namespace apmap::nav {

struct StepLengthFitSettings {
  double min_m = 0.4;  // search interval, m; 0 < min_m < max_m
  double max_m = 1.2;
  int iterations = 20;  // the bracket shrinks by 0.618 each: 0.8 m → 5 µm after 20
};

struct StepLengthFit {
  double step_length_m = 0.0;  // L*
  int evaluations = 0;         // replays of all walks: 2 + iterations
};

// settings: everything but the step-length model, which is set to a constant L. progress, when
// set, is called before each evaluation with the number done (0 … 1 + iterations).
StepLengthFit FitConstantStepLength(const std::vector<RecordedWalk>& walks,
                                    NavigatorSettings settings,
                                    const StepLengthFitSettings& fit = {},
                                    const std::function<void(int)>& progress = {});

}  // namespace apmap::nav
