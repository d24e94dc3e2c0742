#include "apmap/fusion/recorded_walk_fusion.h"

#include <cmath>

#include "apmap/fusion/fused_navigator.h"

namespace apmap::fusion {
namespace {

// Every sample into the fused navigator (nav::ReplayInTimeOrder's sink).
struct FusionSink {
  FusedNavigator& fused;
  void OnRotationVector(const Vec3Sample& s) { fused.PushRotationVector(s.t_s, s.value); }
  void OnGyroscope(const Vec3Sample& s) { fused.PushGyroscope(s.t_s, s.value); }
  void OnMagnetometer(const Vec3Sample& s) { fused.PushMagnetometer(s.t_s, s.value); }
  void OnAccelerometer(std::size_t, const Vec3Sample& s) {
    fused.PushAccelerometer(s.t_s, s.value);
  }
  void OnWifiScan(const WifiScan& scan) { fused.PushWifiScan(scan, nullptr); }
};

}  // namespace

std::vector<position::FusedPoint> FuseRecordedWalk(
    const nav::RecordedStreams& streams, const position::ApMap& map, const position::WallMap* walls,
    const std::optional<FusionStart>& start, const nav::NavigatorSettings& nav_settings,
    const position::ParticleFilterSettings& settings) {
  nav::NavigatorSettings nav = nav_settings;
  if (start) {
    nav.tracker.start_position_m = {start->x_m, start->y_m};
    nav.tracker.start_heading_rad = start->heading_rad;
  }
  FusedNavigator fused(nav);
  fused.StartFusion(map, settings, walls, start.has_value(), start ? start->floor : 0);
  std::vector<position::FusedPoint> out;
  out.reserve(streams.accel.size() / 20 + streams.wifi.size() + 1);  // ≤ ~2.5 steps/s at 50 Hz
  const double t_start_s = streams.FirstTimeS();
  if (fused.filter()->estimate().initialised) {
    position::FusedPoint p = position::ToFusedPoint(fused.filter()->estimate());
    p.t_s = std::isfinite(t_start_s) ? t_start_s : 0.0;
    out.push_back(p);
  }
  fused.SetFusedCallback([&out](const position::FilterEstimate& e, FusedEvent) {
    out.push_back(position::ToFusedPoint(e));
  });
  FusionSink sink{fused};
  nav::ReplayInTimeOrder(streams, sink);
  return out;
}

std::optional<FusionStart> StartFromTruth(const std::vector<TruthPoint>& truth) {
  const nav::StartPose pose = nav::StartPoseFromTruth(truth);
  if (!pose.usable) return std::nullopt;
  return FusionStart{pose.position_m.x(), pose.position_m.y(), pose.heading_rad,
                     truth.front().floor};
}

}  // namespace apmap::fusion
