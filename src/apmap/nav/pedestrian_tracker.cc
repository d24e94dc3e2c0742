#include "apmap/nav/pedestrian_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apmap/core/sensor_limits.h"
#include "apmap/core/units.h"

namespace apmap::nav {

TrackerSettings TrackerSettings::Thesis() {
  TrackerSettings s;
  s.orientation = OrientationSettings::Thesis();
  s.step_length = StepLengthSettings::Thesis();
  s.error_model = ErrorModel::Thesis();
  s.step_heading = StepHeading::kLatest;
  s.place_at_sighting_time = false;
  return s;
}

void TrackerSettings::Validate() const {
  if (!start_position_m.allFinite()) {
    throw std::invalid_argument("TrackerSettings: start_position_m must be finite");
  }
  if (!std::isfinite(start_heading_rad)) {
    throw std::invalid_argument("TrackerSettings: start_heading_rad must be finite");
  }
  gyro_bias.Validate();
  orientation.Validate();
  step_length.Validate();
  error_model.Validate();
  if (step_heading != StepHeading::kLatest && step_heading != StepHeading::kStepMean) {
    throw std::invalid_argument("TrackerSettings: unknown step_heading");
  }
  if (!std::isfinite(max_step_duration_s) || max_step_duration_s <= 0.0 ||
      max_step_duration_s > 10.0) {
    throw std::invalid_argument("TrackerSettings: max_step_duration_s must be in (0, 10]");
  }
  if (!std::isfinite(max_observation_age_s) || max_observation_age_s <= 0.0 ||
      max_observation_age_s > 600.0) {
    throw std::invalid_argument("TrackerSettings: max_observation_age_s must be in (0, 600]");
  }
}

namespace {
const TrackerSettings& Validated(const TrackerSettings& s) {
  s.Validate();
  return s;
}
}  // namespace

PedestrianTracker::PedestrianTracker(const TrackerSettings& settings)
    : settings_(Validated(settings)),
      bias_(settings.gyro_bias),
      orientation_(settings.orientation, settings.start_heading_rad),
      step_length_(settings.step_length),
      dead_reckoning_(settings.start_position_m),
      history_t_s_(kHistory, 0.0),
      history_heading_rad_(kHistory, 0.0),
      step_history_(kPositionHistory) {
  Reset();
}

void PedestrianTracker::Reset() {
  bias_.Reset();
  orientation_.Reset(settings_.start_heading_rad);
  dead_reckoning_.Reset(settings_.start_position_m);
  last_point_ = TrajectoryPoint{};
  last_point_.position_m = settings_.start_position_m;
  last_point_.heading_rad = settings_.start_heading_rad;
  started_ = false;
  t_start_s_ = t_latest_s_ = 0.0;
  still_end_seen_s_ = 0.0;
  dropped_ = 0;
  time_jumps_ = 0;
  history_next_ = 0;
  history_size_ = 0;
  unwrapped_heading_rad_ = settings_.start_heading_rad;
  last_step_t_s_ = 0.0;
  have_step_ = false;
  step_history_next_ = 0;
  step_history_size_ = 0;
  last_sighting_s_.clear();
  stale_observations_ = 0;
  repeated_observations_ = 0;
}

void PedestrianTracker::RecordHeading(double t_s) {
  const double heading = orientation_.heading_rad();
  unwrapped_heading_rad_ += WrapAngleRad(heading - unwrapped_heading_rad_);
  history_t_s_[history_next_] = t_s;
  history_heading_rad_[history_next_] = unwrapped_heading_rad_;
  history_next_ = (history_next_ + 1) % kHistory;
  history_size_ = std::min(history_size_ + 1, kHistory);
}

double PedestrianTracker::StepHeadingRad(double t_step_s) const {
  const double latest = orientation_.heading_rad();
  if (settings_.step_heading == StepHeading::kLatest || history_size_ == 0) return latest;
  double t_from = t_step_s - settings_.max_step_duration_s;
  if (have_step_) t_from = std::max(t_from, last_step_t_s_);
  // Walk back from the newest entry: mean of the headings in (t_from, t_step].
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < history_size_; ++k) {
    const std::size_t i = (history_next_ + kHistory - 1 - k) % kHistory;
    const double t = history_t_s_[i];
    if (t <= t_from) break;
    if (t > t_step_s) continue;
    sum += history_heading_rad_[i];
    ++n;
  }
  return n > 0 ? WrapAngleRad(sum / static_cast<double>(n)) : latest;
}

bool PedestrianTracker::IsTimeJump(double t_s) const {
  return started_ && t_s > t_latest_s_ + kMaxTimeJumpS;
}

bool PedestrianTracker::Admit(double t_s, const Eigen::Vector3d& value, double limit) {
  if (std::isfinite(t_s) && WithinRange(value, limit) && !IsTimeJump(t_s)) return true;
  ++dropped_;
  if (IsTimeJump(t_s)) ++time_jumps_;
  return false;
}

void PedestrianTracker::NoteTime(double t_s) {
  if (!started_) {
    started_ = true;
    t_start_s_ = t_s;
    t_latest_s_ = t_s;
    last_point_.t_s = t_s;
  } else if (t_s > t_latest_s_) {
    t_latest_s_ = t_s;
  }
}

void PedestrianTracker::AfterBiasSample() {
  // A newly accepted still block: the phone has not moved since the start, so the rotation
  // integrated so far is bias only. Take the new bias and restart from the still attitude.
  if (bias_.found() && bias_.still_end_t_s() > still_end_seen_s_) {
    still_end_seen_s_ = bias_.still_end_t_s();
    orientation_.SetGyroBias(bias_.bias_radps());
    orientation_.ResetRelativeRotation();
  }
}

bool PedestrianTracker::PushAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  if (!Admit(t_s, accel_body_mps2, kMaxAccelMps2)) return false;
  NoteTime(t_s);
  if (bias_.searching()) {
    bias_.AddAccelerometer(t_s, accel_body_mps2);
    AfterBiasSample();
  }
  orientation_.UpdateAccelerometer(t_s, accel_body_mps2);
  return true;
}

bool PedestrianTracker::PushGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps) {
  if (!Admit(t_s, omega_body_radps, kMaxGyroRadps)) return false;
  NoteTime(t_s);
  if (bias_.searching()) {
    bias_.AddGyroscope(t_s, omega_body_radps);
    AfterBiasSample();
  }
  orientation_.UpdateGyroscope(t_s, omega_body_radps);
  if (settings_.step_heading == StepHeading::kStepMean) RecordHeading(t_s);
  return true;
}

bool PedestrianTracker::PushMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut) {
  if (!Admit(t_s, mag_body_ut, kMaxMagUt)) return false;
  NoteTime(t_s);
  orientation_.UpdateMagnetometer(t_s, mag_body_ut);
  return true;
}

bool PedestrianTracker::PushRotationVector(double t_s, const Eigen::Vector3d& rotation_vector) {
  // A rotation vector is axis·sin(θ/2): 1.001 allows for the rounding of the logged digits.
  if (!Admit(t_s, rotation_vector, 1.001)) return false;
  NoteTime(t_s);
  orientation_.UpdateRotationVector(t_s, rotation_vector);
  return true;
}

const TrajectoryPoint& PedestrianTracker::PushStep(const StepEvent& step) {
  const double t_s = std::isfinite(step.t_s) ? step.t_s : t_latest_s_;
  NoteTime(t_s);
  const double heading = StepHeadingRad(t_s);
  last_step_t_s_ = t_s;
  have_step_ = true;
  const double length = step_length_.LengthM(step);
  dead_reckoning_.Step(heading, length);
  last_point_.t_s = t_s;
  last_point_.position_m = dead_reckoning_.position_m();
  last_point_.heading_rad = heading;
  last_point_.step_length_m = length;
  last_point_.error_m = ErrorM(t_s);
  last_point_.step_index = dead_reckoning_.steps();
  step_history_[step_history_next_] = last_point_;
  step_history_next_ = (step_history_next_ + 1) % kPositionHistory;
  step_history_size_ = std::min(step_history_size_ + 1, kPositionHistory);
  if (step_callback_) step_callback_(last_point_);
  return last_point_;
}

double PedestrianTracker::ErrorM(double t_s) const {
  const double elapsed = started_ ? std::max(0.0, t_s - t_start_s_) : 0.0;
  return settings_.error_model.ErrorM(elapsed, dead_reckoning_.distance_from_start_m());
}

bool PedestrianTracker::PositionAt(double t_s, Eigen::Vector2d& position_m, double& error_m) const {
  // Newest step at or before t_s; before the first kept step: the start, if nothing was lost.
  for (std::size_t k = 0; k < step_history_size_; ++k) {
    const std::size_t i = (step_history_next_ + kPositionHistory - 1 - k) % kPositionHistory;
    if (step_history_[i].t_s <= t_s) {
      position_m = step_history_[i].position_m;
      error_m = step_history_[i].error_m;
      return true;
    }
  }
  if (dead_reckoning_.steps() > static_cast<std::int64_t>(step_history_size_)) return false;
  position_m = settings_.start_position_m;
  error_m = ErrorM(t_s);
  return true;
}

int PedestrianTracker::PushWifiScan(const WifiScan& scan, std::vector<Measurement>* out) {
  const double t_s = std::isfinite(scan.t_s) ? scan.t_s : t_latest_s_;
  if (IsTimeJump(t_s)) {  // e(t) and the position would be extrapolated across the jump
    ++dropped_;
    ++time_jumps_;
    return 0;
  }
  NoteTime(t_s);
  const Eigen::Vector2d p_now = dead_reckoning_.position_m();
  const double e_now = ErrorM(t_s);
  int accepted = 0;
  for (const WifiObservation& obs : scan.observations) {
    Measurement m;
    m.t_s = t_s;
    m.x_m = p_now.x();
    m.y_m = p_now.y();
    m.e_m = e_now;
    if (settings_.place_at_sighting_time && std::isfinite(obs.age_s) && obs.age_s > 0.0) {
      if (obs.age_s > settings_.max_observation_age_s) {
        ++stale_observations_;
        continue;
      }
      m.t_s = t_s - obs.age_s;
      Eigen::Vector2d p;
      if (!PositionAt(m.t_s, p, m.e_m)) {
        ++stale_observations_;
        continue;
      }
      m.x_m = p.x();
      m.y_m = p.y();
    }
    if (settings_.place_at_sighting_time) {
      const auto [it, inserted] = last_sighting_s_.try_emplace(obs.bssid, m.t_s);
      if (!inserted) {
        // Same sighting when within 1 ms: t_scan − age of one cached sighting varies in the
        // last bits between scans, and the logs' clocks tick in milliseconds.
        constexpr double kSameSighting_s = 1e-3;
        if (m.t_s <= it->second + kSameSighting_s) {
          ++repeated_observations_;
          continue;
        }
        it->second = m.t_s;
      }
    }
    ++accepted;
    if (out == nullptr) continue;
    m.bssid = obs.bssid;
    m.ssid = obs.ssid;
    m.freq_mhz = obs.freq_mhz;
    m.rssi_dbm = obs.rssi_dbm;
    out->push_back(std::move(m));
  }
  return accepted;
}

TrackerStatus PedestrianTracker::status() const {
  TrackerStatus s;
  s.gyro_bias_found = bias_.found();
  s.gyro_bias_radps = bias_.bias_radps();
  s.still_duration_s = bias_.still_duration_s();
  s.attitude_source = orientation_.attitude_source();
  s.steps = dead_reckoning_.steps();
  s.dropped_samples = dropped_ + orientation_.dropped_samples();
  s.time_jumps = time_jumps_;
  s.gyro_gaps = orientation_.gyro_gaps();
  s.path_length_m = dead_reckoning_.path_length_m();
  s.stale_observations = stale_observations_;
  s.repeated_observations = repeated_observations_;
  return s;
}

}  // namespace apmap::nav
