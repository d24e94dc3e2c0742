#include "track_survey.h"

#include "apmap/formats/site/floor_plan_file.h"
#include "apmap/fusion/floor_plan_matching.h"
#include "apmap/nav/waypoint_pinning.h"
#include "cli_common.h"

namespace apmap::cli {

SurveyMode PrepareSurveyMode(bool pin_waypoints, const std::string& floor_map) {
  if (pin_waypoints && !floor_map.empty()) {
    throw CommandError("--pin-waypoints and --floor-map are two survey modes: choose one", 2);
  }
  SurveyMode mode;
  mode.pin_waypoints = pin_waypoints;
  if (!floor_map.empty()) {
    RequireInputFile(floor_map);
    mode.walls.emplace(formats::ReadFloorPlanWalls(floor_map));
  }
  return mode;
}

void CheckSurveyLog(const SurveyMode& mode, const std::string& log_path,
                    const formats::SensorLog& log) {
  if (mode.pin_waypoints && log.truth.size() < 2) {
    throw CommandError(log_path + ": --pin-waypoints needs at least two ground-truth points");
  }
}

Eigen::Vector2d ApplySurveyMode(const SurveyMode& mode, const formats::SensorLog& log,
                                const nav::ErrorModel& error_model,
                                const fusion::FusionStart& start, nav::ReplayResult& run) {
  Eigen::Vector2d start_xy(start.x_m, start.y_m);
  if (mode.walls) {  // the path kept inside the floor plan's walls: the replay's steps filtered
    const double t_start_s = run.trajectory.empty() ? 0.0 : run.trajectory.front().t_s;
    fusion::MoveToTrajectory(fusion::MatchToFloorPlan(run.steps, t_start_s, *mode.walls, start),
                             run.steps, run.measurements);
  }
  if (mode.pin_waypoints) {  // the path through the ground-truth points
    nav::WaypointPinningSettings pin;
    pin.error_model = error_model;
    const nav::WaypointPinning pinning(run.trajectory, log.truth, pin);
    start_xy = pinning.Apply(run.trajectory.front().t_s, start_xy);
    nav::PinToWaypoints(pinning, run.steps, run.measurements);
  }
  return start_xy;
}

}  // namespace apmap::cli
