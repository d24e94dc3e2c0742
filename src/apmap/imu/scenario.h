// Analytic trajectories that produce the true specific force and angular rate of a phone
// (GTSAM's scenario pattern: trajectory → synthetic IMU → estimator → compare with truth).
//
// Frames (docs/notation.md): world = ENU, z up, gravity g_world = (0, 0, −g); body = the
// phone's sensor frame (thesis §2.5, x right, y up the screen, z out of the screen).
// q_world_body rotates body vectors into the world. The accelerometer measures specific force
//   f_body = q_world_body⁻¹ ⊙ (a_world − g_world)     (so a phone lying still reads +g on z)
// and the gyroscope ω_body, with q̇ = ½ q ⊗ (0, ω_body).
//
// Scenarios: still; constant rotation (about a body axis, from an initial attitude); walk — a
// person holding the phone flat, screen up, its y axis along the walking direction, walking at
// speed v with step-synchronous oscillations (vertical bounce A·sin(2πf·t), forward surge
// v + B·sin(2πf·t)) and smooth turns (raised-cosine yaw rate) between straight legs.
#pragma once

#include <memory>
#include <vector>

#include "apmap/core/quaternion.h"
#include "apmap/core/units.h"

namespace apmap::imu {

struct TrajectoryState {
  double t_s = 0.0;
  Quaternion q_world_body = Quaternion::Identity();
  Vector3 p_world = Vector3::Zero();              // m
  Vector3 v_world = Vector3::Zero();              // m/s
  Vector3 omega_body = Vector3::Zero();           // rad/s
  Vector3 specific_force_body = Vector3::Zero();  // m/s²
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  // State at time t_s (0 ≤ t_s ≤ duration_s(); clamped outside). Never throws.
  virtual TrajectoryState At(double t_s) const = 0;
  virtual double duration_s() const = 0;
  // True step times (walk only; empty otherwise).
  virtual std::vector<double> StepTimes() const { return {}; }
};

// Lying still at attitude q_world_body.
std::unique_ptr<Scenario> MakeStillScenario(double duration_s, const Quaternion& q_world_body,
                                            double gravity_mps2 = kStandardGravity);

// Rotating at constant omega_body (rad/s) from q0_world_body, at rest otherwise.
std::unique_ptr<Scenario> MakeConstantRotationScenario(double duration_s,
                                                       const Quaternion& q0_world_body,
                                                       const Vector3& omega_body,
                                                       double gravity_mps2 = kStandardGravity);

struct WalkSettings {
  double duration_s = 60.0;
  double speed_mps = 1.3;            // mean walking speed, > 0
  double step_hz = 1.8;              // steps per second, > 0
  double bounce_m = 0.03;            // vertical oscillation amplitude A, ≥ 0
  double surge_mps = 0.15;           // forward speed oscillation amplitude B, in [0, speed)
  double leg_s = 10.0;               // straight walking between turns, > 0
  double turn_rad = kPi / 2.0;       // heading change of each turn (+ = left)
  double turn_s = 2.0;               // duration of a turn, > 0
  double initial_heading_rad = 0.0;  // walking direction, from east counter-clockwise
  double gravity_mps2 = kStandardGravity;
};

// Throws std::invalid_argument for settings outside their ranges.
std::unique_ptr<Scenario> MakeWalkScenario(const WalkSettings& settings);

}  // namespace apmap::imu
