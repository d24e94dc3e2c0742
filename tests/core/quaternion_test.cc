#include "apmap/core/quaternion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "apmap/core/units.h"

namespace apmap {
namespace {

TEST(Quaternion, RotationVectorAboutZRotatesXIntoY) {
  const Quaternion q = QuaternionFromRotationVector(Vector3(0, 0, kPi / 2));
  const Vector3 v = Rotate(q, Vector3::UnitX());
  EXPECT_NEAR(v.x(), 0.0, 1e-15);
  EXPECT_NEAR(v.y(), 1.0, 1e-15);
  EXPECT_NEAR(q.w(), std::cos(kPi / 4), 1e-15);
}

TEST(Quaternion, RotationVectorRoundTrip) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    Vector3 r(u(rng), u(rng), u(rng));
    if (r.norm() >= kPi) r *= 3.0 / r.norm();
    const Vector3 back = RotationVectorFromQuaternion(QuaternionFromRotationVector(r));
    EXPECT_LT((back - r).norm(), 1e-12) << r.transpose();
  }
}

TEST(Quaternion, TinyRotationVectorKeepsPrecision) {
  const Vector3 r(1e-9, -2e-9, 3e-9);
  const Quaternion q = QuaternionFromRotationVector(r);
  EXPECT_NEAR(q.x(), 0.5e-9, 1e-24);
  EXPECT_NEAR(q.norm(), 1.0, 1e-16);
  EXPECT_LT((RotationVectorFromQuaternion(q) - r).norm(), 1e-22);
}

TEST(Quaternion, CompositionAppliesRightOperandFirst) {
  const Quaternion about_z = QuaternionFromYaw(kPi / 2);
  const Quaternion about_x = QuaternionFromRotationVector(Vector3(kPi / 2, 0, 0));
  // First about x (y -> z), then about z (z stays z).
  const Vector3 v = Rotate(Compose(about_z, about_x), Vector3::UnitY());
  EXPECT_NEAR((v - Vector3::UnitZ()).norm(), 0.0, 1e-15);
}

TEST(Quaternion, YawOfYawQuaternion) {
  for (double yaw_deg = -179.0; yaw_deg <= 180.0; yaw_deg += 7.0) {
    EXPECT_NEAR(YawRad(QuaternionFromYaw(DegToRad(yaw_deg))), DegToRad(yaw_deg), 1e-12);
  }
}

TEST(Quaternion, YawDefinedWhenBodyXIsVertical) {
  // Pitch the x axis up to vertical, then yaw by 30°: yaw is taken from the body y axis.
  const Quaternion q = Compose(QuaternionFromYaw(DegToRad(30.0)),
                               QuaternionFromRotationVector(Vector3(0, -kPi / 2, 0)));
  EXPECT_NEAR(YawRad(q), DegToRad(30.0), 1e-9);
}

TEST(Quaternion, UnitNormAfterMillionSmallUpdates) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.5);
  Quaternion q = Quaternion::Identity();
  Vector3 omega0 = Vector3::Zero();
  for (int i = 0; i < 1'000'000; ++i) {
    const Vector3 omega1(n(rng), n(rng), n(rng));
    q = IntegrateGyroTrapezoid(q, omega0, omega1, 0.005);
    omega0 = omega1;
  }
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
}

TEST(Quaternion, ConstantRateIntegratesToExactAngle) {
  // 200 Hz for 10 s at 0.3 rad/s about z: 3 rad, exact for constant rate.
  Quaternion q = Quaternion::Identity();
  const Vector3 omega(0, 0, 0.3);
  for (int i = 0; i < 2000; ++i) q = IntegrateGyroTrapezoid(q, omega, omega, 0.005);
  EXPECT_NEAR(YawRad(q), 3.0, 1e-10);
}

TEST(Units, WrapAngle) {
  EXPECT_NEAR(WrapAngleRad(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngleRad(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngleRad(-0.5), -0.5, 1e-15);
}

}  // namespace
}  // namespace apmap
