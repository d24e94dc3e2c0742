#include "apmap/nav/initial_attitude.h"

#include <gtest/gtest.h>

#include "apmap/core/units.h"

namespace apmap::nav {
namespace {

double AngleBetween(const Quaternion& a, const Quaternion& b) { return a.angularDistance(b); }

// World (ENU) field in the northern hemisphere: north and down, inclination ~60°.
const Eigen::Vector3d kMagWorld(0.0, 22.0, -40.0);
const Eigen::Vector3d kGravityWorld(0.0, 0.0, kStandardGravity);

TEST(InitialAttitude, RecoversArbitraryOrientation) {
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1.4, 0.3, -2.5),
                                   Eigen::Vector3d(-0.5, 1.2, 2.9), Eigen::Vector3d(0, 0, 0)}) {
    const Quaternion q_world_body = QuaternionFromRotationVector(r);
    const Eigen::Vector3d g_body = q_world_body.conjugate() * kGravityWorld;
    const Eigen::Vector3d m_body = q_world_body.conjugate() * kMagWorld;
    const InitialAttitude att = AttitudeFromGravityMagnetic(g_body, m_body, true);
    EXPECT_EQ(att.source, AttitudeSource::kGravityMagnetic);
    EXPECT_LT(AngleBetween(att.q_world_body, q_world_body), 1e-9) << r.transpose();
  }
}

TEST(InitialAttitude, ThesisAxesForPhoneFlatFacingNorth) {
  // Phone flat, screen up, top pointing north: body = world.
  const InitialAttitude att = AttitudeFromGravityMagnetic(kGravityWorld, kMagWorld, true);
  EXPECT_LT(att.q_world_body.angularDistance(Quaternion::Identity()), 1e-12);
}

TEST(InitialAttitude, GravityOnlyLevelsWithYawZero) {
  const Quaternion q_world_body = QuaternionFromRotationVector(Eigen::Vector3d(0.3, -0.2, 1.0));
  const Eigen::Vector3d g_body = q_world_body.conjugate() * kGravityWorld;
  const InitialAttitude att = AttitudeFromGravityMagnetic(g_body, Eigen::Vector3d::Zero(), false);
  EXPECT_EQ(att.source, AttitudeSource::kGravityOnly);
  // Level: the estimated world z in body coordinates equals the measured gravity direction.
  const Eigen::Vector3d up_body = att.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((up_body - g_body.normalized()).norm(), 1e-12);
  // Yaw 0: the body x axis points east (no north component) once levelled.
  const Eigen::Vector3d x_world = att.q_world_body * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_world.y(), 0.0, 1e-12);
  EXPECT_GT(x_world.x(), 0.0);
}

TEST(InitialAttitude, DegenerateMagnetometerFallsBack) {
  // Field parallel to gravity, and a field too weak: both fall back to gravity only.
  EXPECT_EQ(AttitudeFromGravityMagnetic(kGravityWorld, Eigen::Vector3d(0, 0, -45), true).source,
            AttitudeSource::kGravityOnly);
  EXPECT_EQ(AttitudeFromGravityMagnetic(kGravityWorld, Eigen::Vector3d(0, 1, -1), true).source,
            AttitudeSource::kGravityOnly);
  EXPECT_EQ(AttitudeFromGravityMagnetic(Eigen::Vector3d::Zero(), kMagWorld, true).source,
            AttitudeSource::kNone);
}

TEST(InitialAttitude, GravityOnlyWithBodyXVertical) {
  // Phone standing on its side: body x up.
  const InitialAttitude att =
      AttitudeFromGravityMagnetic(Eigen::Vector3d(9.8, 0, 0), Eigen::Vector3d::Zero(), false);
  EXPECT_EQ(att.source, AttitudeSource::kGravityOnly);
  const Eigen::Vector3d up_body = att.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((up_body - Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

}  // namespace
}  // namespace apmap::nav
