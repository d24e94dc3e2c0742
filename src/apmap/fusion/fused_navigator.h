// The phone-side navigator with PDR + WiFi fusion (issue 10, part 3): nav::Navigator
// (steps, heading, dead reckoning, WiFi measurements) and, once an AP map is set,
// position::ParticleFilter moved by every step the navigator completes and weighted by every
// WiFi scan. One streaming engine for the C API (capi/apmap_nav.h, apmap_nav_set_ap_map) and
// for recorded logs (recorded_walk_fusion.h), so a replayed walk is exactly what a phone
// computes sample by sample.
//
// Known start: the filter starts at the navigator's position when the map is set, with heading
// offset 0 (the navigator's own start heading is the frame its steps come in). Unknown start:
// the first scan with a map AP initialises the cloud (particle_filter.h), with the heading
// offset uniform, or, when the navigator's heading is absolute (HeadingReference kAbsolute or
// kAbsoluteStart: magnetic north and the site's rotation), as at a known start.
//
// Per sample nothing is allocated beyond what Navigator and ParticleFilter allocate (both:
// nothing per sensor sample; the filter's per-scan key lookups). Not copyable or movable: the
// navigator's step callback refers to this object.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/nav/navigator.h"
#include "apmap/position/ap_map.h"
#include "apmap/position/particle_filter.h"
#include "apmap/position/wall_map.h"

namespace apmap::fusion {

// What produced a fused estimate.
enum class FusedEvent : std::uint8_t {
  kStep,  // the filter was moved by a step
  kScan,  // a scan weighted (or initialised) the filter
};

class FusedNavigator {
 public:
  // Throws std::invalid_argument for invalid settings (nav::NavigatorSettings::Validate).
  explicit FusedNavigator(const nav::NavigatorSettings& settings = {});
  FusedNavigator(const FusedNavigator&) = delete;
  FusedNavigator& operator=(const FusedNavigator&) = delete;

  // Starts fusion against map (and walls, may be null), which must outlive the fusion (until
  // StopFusion, the next StartFusion or destruction). known_start: from the navigator's
  // current position, heading offset 0, on start_floor (maps with floors); else unknown start.
  // Throws std::invalid_argument for invalid settings (the previous fusion, if any, is kept).
  void StartFusion(const position::ApMap& map, const position::ParticleFilterSettings& settings,
                   const position::WallMap* walls, bool known_start, int start_floor = 0);
  void StopFusion();  // the filter is dropped; the navigator goes on

  // As nav::Navigator; every completed step also moves the filter.
  int PushAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2);
  void PushGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps) {
    navigator_.PushGyroscope(t_s, omega_body_radps);
  }
  void PushMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut) {
    navigator_.PushMagnetometer(t_s, mag_body_ut);
  }
  void PushRotationVector(double t_s, const Eigen::Vector3d& rotation_vector) {
    navigator_.PushRotationVector(t_s, rotation_vector);
  }
  // The scan's measurements to *out (nullptr: none kept), as nav::Navigator; then the scan
  // weights the filter (its BSSIDs must be in the map's form: lower-case, ':'-separated).
  // Returns the number of measurements.
  int PushWifiScan(const WifiScan& scan, std::vector<Measurement>* out);

  // Called for every step the navigator completes (before the filter moves).
  void SetStepCallback(std::function<void(const nav::TrajectoryPoint&)> callback) {
    step_callback_ = std::move(callback);
  }
  // Called with the filter's estimate after every step and every used scan, once initialised.
  void SetFusedCallback(std::function<void(const position::FilterEstimate&, FusedEvent)> callback) {
    fused_callback_ = std::move(callback);
  }

  const nav::Navigator& navigator() const { return navigator_; }
  // The filter; nullptr while no map is set.
  const position::ParticleFilter* filter() const { return filter_.get(); }

 private:
  void OnStep(const nav::TrajectoryPoint& p);

  nav::Navigator navigator_;
  std::unique_ptr<position::ParticleFilter> filter_;
  std::function<void(const nav::TrajectoryPoint&)> step_callback_;
  std::function<void(const position::FilterEstimate&, FusedEvent)> fused_callback_;
};

}  // namespace apmap::fusion
