#include "position_fusion.h"

#include "apmap/nav/replay.h"

namespace apmap::cli {

std::vector<position::FusedPoint> FuseLog(const formats::SensorLog& log, const position::ApMap& map,
                                          const position::WallMap* walls,
                                          const std::optional<FusionStart>& start,
                                          const nav::NavigatorSettings& nav_settings,
                                          const position::ParticleFilterSettings& settings) {
  nav::NavigatorSettings nav = nav_settings;
  if (start) {
    nav.tracker.start_position_m = {start->x_m, start->y_m};
    nav.tracker.start_heading_rad = start->heading_rad;
  }
  const nav::ReplayResult replay = nav::ReplayNavigator(nav, log.accel, log.gyro, log.mag);
  std::vector<position::PdrStep> steps;
  steps.reserve(replay.steps.size());
  for (const nav::TrajectoryPoint& p : replay.steps) {
    steps.push_back({p.t_s, p.step_length_m, p.heading_rad});
  }
  position::ParticleFilter filter(map, settings, walls);
  const double t_start_s = replay.trajectory.empty() ? 0.0 : replay.trajectory.front().t_s;
  if (start) filter.StartKnown({start->x_m, start->y_m, start->floor, 0.0});
  return position::FuseWalk(filter, steps, log.wifi, t_start_s);
}

std::optional<FusionStart> StartFromTruth(const formats::SensorLog& log) {
  const nav::StartPose pose = nav::StartPoseFromTruth(log.truth);
  if (!pose.usable) return std::nullopt;
  return FusionStart{pose.position_m.x(), pose.position_m.y(), pose.heading_rad,
                     log.truth.front().floor};
}

}  // namespace apmap::cli
