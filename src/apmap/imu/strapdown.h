// Strapdown inertial navigation (thesis §4.1; Titterton & Weston ch. 3).
//
// Orientation by quaternion integration of the gyroscope, q ← q ⊗ q(ω·δt) (rotation-vector
// increment, thesis §2.6.2); the specific force is rotated to the world frame, gravity added
// back (a_w = q ⊙ f_b ⊙ q⁻¹ + g_w, g_w = (0, 0, −g)), and integrated twice:
// v ← v + a_w·δt, p ← p + ½(v_old + v_new)·δt (exact for constant acceleration, so the §4.1
// example — a constant 1° tilt error giving 77.04 m after 30 s — is reproduced to 1e-9).
// A foot-mounted variant applies zero-velocity updates (v ← 0) and orientation fixes (q ← a
// known attitude) when told to (thesis §4.2.2, Fig. 4.4).
#pragma once

#include "apmap/core/quaternion.h"
#include "apmap/core/units.h"

namespace apmap::imu {

struct StrapdownState {
  Quaternion q_world_body = Quaternion::Identity();
  Vector3 v_world = Vector3::Zero();  // m/s
  Vector3 p_world = Vector3::Zero();  // m
};

class Strapdown {
 public:
  // gravity_mps2 > 0 (the thesis' example uses 9.81); throws std::invalid_argument otherwise.
  explicit Strapdown(const StrapdownState& initial, double gravity_mps2 = kStandardGravity);

  // One step with body rate (rad/s) and specific force (m/s²) held over dt_s ≥ 0 (a negative
  // or non-finite dt is ignored). Never throws.
  void Update(const Vector3& omega_body, const Vector3& specific_force_body, double dt_s);
  void ZeroVelocity() { state_.v_world.setZero(); }
  void SetOrientation(const Quaternion& q_world_body) {
    state_.q_world_body = q_world_body.normalized();
  }
  const StrapdownState& state() const { return state_; }

 private:
  StrapdownState state_;
  Vector3 gravity_world_;
};

}  // namespace apmap::imu
