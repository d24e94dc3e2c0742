// The rotation θ of a site's map (local frame) from magnetic north (world frame), q_world_local
// = Rz(θ) (docs/navigation.md), estimated from walks with ground truth that were dead-reckoned
// with an absolute heading (OrientationSettings::heading_reference kAbsolute, local_rotation_rad =
// 0), so that each estimated displacement is in world coordinates and each truth displacement in
// local ones. For consecutive truth points j−1, j of a walk with truth displacement Δ_j
// (local) and estimated displacement Δ̂_j (world, between the same times):
//   d_j = angle(Δ̂_j) − angle(Δ_j),   θ = atan2(Σ w_j sin d_j, Σ w_j cos d_j),  w_j = |Δ_j|,
// a length-weighted circular mean over segments of at least min_segment_m. θ folds magnetic
// declination, the rotation of the floor plan and the mean phone-to-walker offset into one
// per-site constant; it is a survey calibration, like the reference fingerprints of a site.
// LeaveOneOutRotations gives each walk the θ of all the other walks (for honest evaluation).
#pragma once

#include <vector>

#include "apmap/nav/walk_evaluation.h"

namespace apmap::nav {

struct MapRotationSums {
  double sin_sum = 0.0;  // Σ w sin d
  double cos_sum = 0.0;  // Σ w cos d
  int segments = 0;
};

// The sums of one walk's evaluation (absolute heading, θ = 0). min_segment_m > 0: shorter
// truth segments say little about direction (a 1 m segment and 0.5 m of error is 30°).
MapRotationSums MapRotationSumsOf(const WalkEvaluation& walk, double min_segment_m = 3.0);

// θ in (−π, π] from summed sums; 0 when there is no segment.
double MapRotationRad(const MapRotationSums& sums);

// For every walk, θ from the sums of all other walks.
std::vector<double> LeaveOneOutRotations(const std::vector<WalkEvaluation>& walks,
                                         double min_segment_m = 3.0);

struct AbsoluteHeadingEvaluation {
  std::vector<WalkEvaluation> walks;  // each with its leave-one-out θ
  std::vector<double> rotation_rad;   // θ used for each walk
};

// Absolute-heading evaluation without using a walk's own truth for its θ: replays all walks
// with θ = 0, takes each walk's θ from the others (LeaveOneOutRotations), replays each again.
// settings: heading_source kAhrs or kRotationVector; θ is always estimated with kAbsolute,
// the second replay uses `reference` (kAbsolute or kAbsoluteStart).
AbsoluteHeadingEvaluation EvaluateWalksAbsoluteHeading(
    const std::vector<RecordedWalk>& walks, NavigatorSettings settings,
    HeadingReference reference = HeadingReference::kAbsolute, double min_segment_m = 3.0);

}  // namespace apmap::nav
