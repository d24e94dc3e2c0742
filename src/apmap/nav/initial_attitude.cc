#include "apmap/nav/initial_attitude.h"

#include <Eigen/Geometry>
#include <cmath>

namespace apmap::nav {

InitialAttitude AttitudeFromGravityMagnetic(const Eigen::Vector3d& gravity_body,
                                            const Eigen::Vector3d& mag_body, bool has_mag) {
  InitialAttitude out;
  const double g_norm = gravity_body.norm();
  if (!gravity_body.allFinite() || g_norm < 1e-9) return out;
  const Eigen::Vector3d z_w = gravity_body / g_norm;
  Eigen::Vector3d x_w = Eigen::Vector3d::Zero();
  bool magnetic = false;
  if (has_mag && mag_body.allFinite()) {
    const double m_norm = mag_body.norm();
    const Eigen::Vector3d cross = mag_body.cross(z_w);  // |m × ẑ| = |m| sin(angle(m, g))
    if (m_norm >= kMinFieldUt && cross.norm() >= m_norm * std::sin(kMinMagGravityAngleRad)) {
      x_w = cross.normalized();
      magnetic = true;
    }
  }
  if (!magnetic) {
    // Yaw 0: the body x axis, projected on the horizontal plane, is world east. When the body
    // x axis is nearly vertical, use the body y axis, which then lies 90° counter-clockwise
    // of east (x = y × z).
    const Eigen::Vector3d bx = Eigen::Vector3d::UnitX() - z_w.x() * z_w;
    if (bx.norm() > 0.1) {
      x_w = bx.normalized();
    } else {
      const Eigen::Vector3d by = (Eigen::Vector3d::UnitY() - z_w.y() * z_w).normalized();
      x_w = by.cross(z_w).normalized();
    }
  }
  const Eigen::Vector3d y_w = z_w.cross(x_w);
  Eigen::Matrix3d r_body_world;  // columns: world axes in body coordinates
  r_body_world.col(0) = x_w;
  r_body_world.col(1) = y_w;
  r_body_world.col(2) = z_w;
  out.q_world_body = Quaternion(Eigen::Matrix3d(r_body_world.transpose())).normalized();
  out.source = magnetic ? AttitudeSource::kGravityMagnetic : AttitudeSource::kGravityOnly;
  return out;
}

}  // namespace apmap::nav
