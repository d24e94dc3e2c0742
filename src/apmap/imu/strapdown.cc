#include "apmap/imu/strapdown.h"

#include <cmath>
#include <stdexcept>

namespace apmap::imu {

Strapdown::Strapdown(const StrapdownState& initial, double gravity_mps2)
    : state_(initial), gravity_world_(0.0, 0.0, -gravity_mps2) {
  if (!(gravity_mps2 > 0.0)) throw std::invalid_argument("gravity must be positive");
  state_.q_world_body.normalize();
}

void Strapdown::Update(const Vector3& omega_body, const Vector3& specific_force_body, double dt_s) {
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) return;
  const Vector3 a_world = state_.q_world_body * specific_force_body + gravity_world_;
  const Vector3 v_new = state_.v_world + a_world * dt_s;
  state_.p_world += 0.5 * (state_.v_world + v_new) * dt_s;
  state_.v_world = v_new;
  state_.q_world_body =
      (state_.q_world_body * QuaternionFromRotationVector(omega_body * dt_s)).normalized();
}

}  // namespace apmap::imu
