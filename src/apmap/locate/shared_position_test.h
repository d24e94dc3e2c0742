// Whether BSSIDs grouped as one physical AP (dual_band.h) really share a position: a
// likelihood-ratio test of "one position" against "one position per BSSID".
//
// The shared fit has 2(G − 1) fewer unknowns; with s² the separate fits' residual variance,
// (SSR_shared − Σ SSR_alone)/s² is χ² with 2(G − 1) degrees of freedom when the BSSIDs are one
// AP. Rejected above the 99.9 % quantile (Wilson–Hilferty approximation): a false merge costs
// more than a missed one, and spatially correlated residuals make the test reject too often,
// not too rarely. A BSSID with too few bins (< min_points) for a fit of its own counts as
// fitting its bins exactly (SSR 0, no degrees of freedom), which only makes the test stricter;
// s² then comes from the others, or from the shared fit when none has a fit of its own.
#pragma once

#include <span>

#include "apmap/locate/joint_estimator.h"

namespace apmap::locate {

bool SharedPositionFits(const JointEstimate& shared, std::span<const JointEstimate> alone,
                        int min_points);

}  // namespace apmap::locate
