// The survey modes of `apmap track` (cmd_track.cc): --pin-waypoints corrects the dead-reckoned
// path to pass through the log's ground-truth points (nav/waypoint_pinning.h), --floor-map keeps
// it inside a floor plan's walls (fusion/floor_plan_matching.h). Either moves the step points
// and the measurements of the navigator's replay; without one the replay is written as it is.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "apmap/formats/logs/sensor_log.h"
#include "apmap/fusion/recorded_walk_fusion.h"
#include "apmap/nav/error_model.h"
#include "apmap/nav/replay.h"
#include "apmap/position/wall_map.h"

namespace apmap::cli {

struct SurveyMode {
  bool pin_waypoints = false;
  std::optional<position::WallMap> walls;  // --floor-map's plan
};

// The mode of the options, checked and with its floor plan read before the log is read or
// replayed, so a bad choice fails fast: both modes at once is a bad command line (CommandError,
// exit 2), an unreadable plan bad input (exit 1, with its file and line).
SurveyMode PrepareSurveyMode(bool pin_waypoints, const std::string& floor_map);

// Throws CommandError (exit 1) when the log lacks what the mode needs (pinning: two ground-truth
// points); before the replay too.
void CheckSurveyLog(const SurveyMode& mode, const std::string& log_path,
                    const formats::SensorLog& log);

// Applies the mode to run, the replay from start (its position and heading; floor: the
// measurement file's). Returns the trajectory's start point (pinning moves it).
Eigen::Vector2d ApplySurveyMode(const SurveyMode& mode, const formats::SensorLog& log,
                                const nav::ErrorModel& error_model,
                                const fusion::FusionStart& start, nav::ReplayResult& run);

}  // namespace apmap::cli
