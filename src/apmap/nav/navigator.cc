#include "apmap/nav/navigator.h"

#include <algorithm>

namespace apmap::nav {

NavigatorSettings NavigatorSettings::Thesis() {
  NavigatorSettings s;
  s.tracker = TrackerSettings::Thesis();
  s.step_detector = StepDetectorSettings::Thesis();
  return s;
}

void NavigatorSettings::Validate() const {
  tracker.Validate();
  StepDetector probe(step_detector);  // the detector validates its own settings
}

Navigator::Navigator(const NavigatorSettings& settings)
    : settings_(settings), detector_(settings.step_detector), tracker_(settings.tracker) {}

void Navigator::Reset() {
  detector_.Reset();
  tracker_.Reset();
}

int Navigator::PushAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  if (!tracker_.PushAccelerometer(t_s, accel_body_mps2)) return 0;  // never reaches the filter
  const int n = detector_.Update(t_s, accel_body_mps2);
  int reported = 0;
  for (int k = 0; k < n; ++k) {
    const TrajectoryPoint& p = tracker_.PushStep(detector_.NewStep(k));
    if (reported < kMaxNewSteps) new_points_[static_cast<std::size_t>(reported++)] = p;
  }
  return reported;
}

void Navigator::PushGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps) {
  tracker_.PushGyroscope(t_s, omega_body_radps);
}

void Navigator::PushMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut) {
  tracker_.PushMagnetometer(t_s, mag_body_ut);
}

}  // namespace apmap::nav
