#include "apmap/position/fused_walk.h"

#include <algorithm>
#include <cmath>

namespace apmap::position {
FusedPoint ToFusedPoint(const FilterEstimate& e) {
  return {e.t_s, e.x_m, e.y_m, e.floor, e.has_floor, e.r95_m};
}

std::vector<FusedPoint> FuseWalk(ParticleFilter& filter, const std::vector<PdrStep>& steps,
                                 const std::vector<Scan>& scans, double t_start_s) {
  std::vector<FusedPoint> out;
  out.reserve(steps.size() + scans.size() + 1);
  if (filter.estimate().initialised) {
    FusedPoint p = ToFusedPoint(filter.estimate());
    p.t_s = t_start_s;
    out.push_back(p);
  }
  std::size_t i = 0, k = 0;
  while (i < steps.size() || k < scans.size()) {
    const bool step_next = k == scans.size() || (i < steps.size() && steps[i].t_s <= scans[k].t_s);
    if (step_next) {
      filter.Predict(steps[i++]);
      if (filter.estimate().initialised) out.push_back(ToFusedPoint(filter.estimate()));
    } else if (filter.Update(scans[k++])) {
      out.push_back(ToFusedPoint(filter.estimate()));
    }
  }
  return out;
}

WalkFusionEvaluation EvaluateFusedWalk(const std::vector<FusedPoint>& trajectory,
                                       const std::vector<TruthPoint>& truth) {
  WalkFusionEvaluation out;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const TruthPoint& t = truth[k];
    if (trajectory.empty() || t.t_s < trajectory.front().t_s) {
      ++out.before_first_point;
      continue;
    }
    const auto after =
        std::lower_bound(trajectory.begin(), trajectory.end(), t.t_s,
                         [](const FusedPoint& p, double time_s) { return p.t_s < time_s; });
    FusedPoint at = after == trajectory.end() ? trajectory.back() : *after;
    if (after != trajectory.end() && after != trajectory.begin() && after->t_s > t.t_s) {
      const FusedPoint& a = *(after - 1);
      const double span_s = after->t_s - a.t_s;
      const double w = span_s > 0.0 ? (t.t_s - a.t_s) / span_s : 1.0;
      at.x_m = a.x_m + w * (after->x_m - a.x_m);
      at.y_m = a.y_m + w * (after->y_m - a.y_m);
      at.r95_m = a.r95_m + w * (after->r95_m - a.r95_m);
      if (w < 0.5) at.floor = a.floor;
    }
    ScoredFix s;
    s.t_s = t.t_s;
    s.fix.ok = true;
    s.fix.x_m = at.x_m;
    s.fix.y_m = at.y_m;
    s.fix.floor = at.floor;
    s.fix.has_floor = at.has_floor;
    s.fix.r95_m = at.r95_m;
    s.true_x_m = t.x_m;
    s.true_y_m = t.y_m;
    s.error_m = std::hypot(at.x_m - t.x_m, at.y_m - t.y_m);
    s.inside = s.error_m <= at.r95_m;
    out.points.push_back(s);
  }
  return out;
}

}  // namespace apmap::position
