// The PDR + WiFi particle filter over one phone log, shared by `apmap position` and
// `apmap eval-position` (issue 10): the log's sensors through the streaming navigator
// (nav/replay.h), its steps and WiFi scans through position::ParticleFilter (FuseWalk).
#pragma once

#include <optional>
#include <vector>

#include "apmap/formats/logs/sensor_log.h"
#include "apmap/nav/navigator.h"
#include "apmap/position/fused_walk.h"

namespace apmap::cli {

struct FusionStart {
  double x_m = 0.0, y_m = 0.0;
  double heading_rad = 0.0;  // counter-clockwise from north
  int floor = 0;
};

// start: known start (the navigator starts there with that heading; the filter's heading
// offset is 0 ± its spread); nullopt: unknown start (global localisation from the first scan).
std::vector<position::FusedPoint> FuseLog(const formats::SensorLog& log, const position::ApMap& map,
                                          const position::WallMap* walls,
                                          const std::optional<FusionStart>& start,
                                          const nav::NavigatorSettings& nav_settings,
                                          const position::ParticleFilterSettings& settings);

// Known start from the log's truth as `apmap track` chooses it: the first point, the direction
// to the second (nav::StartPoseFromTruth); nullopt without two distinct points.
std::optional<FusionStart> StartFromTruth(const formats::SensorLog& log);

}  // namespace apmap::cli
