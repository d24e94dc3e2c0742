// A recorded phone walk through the PDR + WiFi fusion (issue 10: `apmap position`, `apmap
// eval-position` without --wifi-only): every stream of the log replayed in time order
// (nav/replay.h, the order nav::ReplayNavigator uses) into a FusedNavigator, so the trajectory
// is what the phone would have computed sample by sample. It holds one point after every step
// and after every scan the filter used, once the filter is initialised; a known start also
// gives a first point at the log's first sample time. Score it with
// position::EvaluateFusedWalk (position/fused_walk.h).
#pragma once

#include <optional>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/nav/navigator.h"
#include "apmap/nav/replay.h"
#include "apmap/position/ap_map.h"
#include "apmap/position/fused_walk.h"
#include "apmap/position/particle_filter.h"
#include "apmap/position/wall_map.h"

namespace apmap::fusion {

struct FusionStart {
  double x_m = 0.0, y_m = 0.0;  // local frame, m
  double heading_rad = 0.0;     // counter-clockwise from local north
  int floor = 0;                // maps with floor numbers
};

// start: known start (the navigator starts there with that heading; the filter's heading
// offset is 0 ± its spread); nullopt: unknown start (global localisation from the first scan).
// walls may be null. Throws std::invalid_argument for invalid settings.
std::vector<position::FusedPoint> FuseRecordedWalk(
    const nav::RecordedStreams& streams, const position::ApMap& map, const position::WallMap* walls,
    const std::optional<FusionStart>& start, const nav::NavigatorSettings& nav_settings,
    const position::ParticleFilterSettings& settings);

// Known start from a log's truth as `apmap track` chooses it: the first point, the direction to
// the second (nav::StartPoseFromTruth), the first point's floor; nullopt without two distinct
// points.
std::optional<FusionStart> StartFromTruth(const std::vector<TruthPoint>& truth);

}  // namespace apmap::fusion
