#include "apmap/fusion/floor_plan_matching.h"

#include <algorithm>

#include "apmap/position/fused_walk.h"

namespace apmap::fusion {
namespace {

constexpr double kMeanErrorPerR95 = 1.25 / 2.4477468306808161;

// The trajectory at t_s: position and r95, linear in time between the points around it.
position::FusedPoint At(const std::vector<position::FusedPoint>& trajectory, double t_s) {
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                       [](const position::FusedPoint& p, double t) { return p.t_s < t; });
  if (after == trajectory.begin()) return trajectory.front();
  if (after == trajectory.end()) return trajectory.back();
  const position::FusedPoint& a = *(after - 1);
  const position::FusedPoint& b = *after;
  const double span_s = b.t_s - a.t_s;
  const double w = span_s > 0.0 ? (t_s - a.t_s) / span_s : 1.0;
  position::FusedPoint p = a;
  p.t_s = t_s;
  p.x_m = a.x_m + w * (b.x_m - a.x_m);
  p.y_m = a.y_m + w * (b.y_m - a.y_m);
  p.r95_m = a.r95_m + w * (b.r95_m - a.r95_m);
  return p;
}

}  // namespace

std::vector<position::FusedPoint> MatchToFloorPlan(
    std::span<const nav::TrajectoryPoint> steps, double t_start_s, const position::WallMap& walls,
    const FusionStart& start, const position::ParticleFilterSettings& settings) {
  const position::ApMap no_aps({});  // steps and walls only
  position::ParticleFilter filter(no_aps, settings, &walls);
  filter.StartKnown({start.x_m, start.y_m, start.floor, 0.0});
  std::vector<position::PdrStep> pdr;
  pdr.reserve(steps.size());
  for (const nav::TrajectoryPoint& p : steps)
    pdr.push_back({p.t_s, p.step_length_m, p.heading_rad});
  return position::FuseWalk(filter, pdr, {}, t_start_s);
}

void MoveToTrajectory(const std::vector<position::FusedPoint>& trajectory,
                      std::vector<nav::TrajectoryPoint>& steps,
                      std::vector<Measurement>& measurements) {
  if (trajectory.empty()) return;
  for (nav::TrajectoryPoint& s : steps) {
    const position::FusedPoint p = At(trajectory, s.t_s);
    s.position_m = {p.x_m, p.y_m};
    s.error_m = kMeanErrorPerR95 * p.r95_m;
  }
  for (Measurement& m : measurements) {
    const position::FusedPoint p = At(trajectory, m.t_s);
    m.x_m = p.x_m;
    m.y_m = p.y_m;
    m.e_m = kMeanErrorPerR95 * p.r95_m;
  }
}

}  // namespace apmap::fusion
