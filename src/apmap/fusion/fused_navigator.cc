#include "apmap/fusion/fused_navigator.h"

namespace apmap::fusion {

FusedNavigator::FusedNavigator(const nav::NavigatorSettings& settings) : navigator_(settings) {
  navigator_.SetStepCallback([this](const nav::TrajectoryPoint& p) { OnStep(p); });
}

void FusedNavigator::StartFusion(const position::ApMap& map,
                                 const position::ParticleFilterSettings& settings,
                                 const position::WallMap* walls, bool known_start,
                                 int start_floor) {
  auto filter = std::make_unique<position::ParticleFilter>(map, settings, walls);  // may throw
  if (known_start) {
    const Eigen::Vector2d& p = navigator_.position_m();
    filter->StartKnown({p.x(), p.y(), start_floor, 0.0});
  } else {
    // An absolute heading puts the steps in the map's frame: the start heading is known.
    filter->StartUnknown(navigator_.settings().tracker.orientation.heading_reference !=
                         nav::HeadingReference::kRelative);
  }
  filter_ = std::move(filter);
}

void FusedNavigator::StopFusion() { filter_.reset(); }

int FusedNavigator::PushAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  return navigator_.PushAccelerometer(t_s, accel_body_mps2);  // steps arrive through OnStep
}

int FusedNavigator::PushWifiScan(const WifiScan& scan, std::vector<Measurement>* out) {
  const int measurements = navigator_.PushWifiScan(scan, out);
  if (filter_ && filter_->Update(scan) && fused_callback_) {
    fused_callback_(filter_->estimate(), FusedEvent::kScan);
  }
  return measurements;
}

void FusedNavigator::OnStep(const nav::TrajectoryPoint& p) {
  if (step_callback_) step_callback_(p);
  if (!filter_) return;
  filter_->Predict({p.t_s, p.step_length_m, p.heading_rad});
  if (filter_->estimate().initialised && fused_callback_) {
    fused_callback_(filter_->estimate(), FusedEvent::kStep);
  }
}

}  // namespace apmap::fusion
