// A grid normalised to its peak, for display (thesis Figures 10.3/10.4: 1 = the most likely
// cell), from either domain the estimators keep (ApResult::grid):
//   probability (thesis G):  v / max v        (all 0 when max v ≤ 0)
//   log-likelihood (loglik, joint profile L): exp(v − max v)
// Both give values in [0, 1] with 1 at the peak.
#pragma once

#include <vector>

#include "apmap/locate/grid.h"

namespace apmap::locate {

enum class GridDomain { kProbability, kLogLikelihood };

// Row-major like grid.values; empty for an empty grid.
std::vector<double> NormaliseToPeak(const Grid& grid, GridDomain domain);

}  // namespace apmap::locate
