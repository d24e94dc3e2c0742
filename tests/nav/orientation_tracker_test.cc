#include "apmap/nav/orientation_tracker.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "apmap/core/units.h"

namespace apmap::nav {
namespace {

// Phone flat (body = world at rest), rotating about the vertical at rate_radps.
void RotateAboutVertical(OrientationTracker& tr, double rate_radps, double duration_s) {
  for (int i = 0; i <= static_cast<int>(duration_s * 100.0); ++i) {
    const double t = 0.01 * i;
    tr.UpdateAccelerometer(t, Eigen::Vector3d(0, 0, kStandardGravity));
    tr.UpdateGyroscope(t, Eigen::Vector3d(0, 0, rate_radps));
  }
}

class BothModes : public ::testing::TestWithParam<HeadingMode> {};

TEST_P(BothModes, StartHeadingHoldsAtT0AndTurnsCounterClockwise) {
  OrientationSettings s;
  s.heading_mode = GetParam();
  OrientationTracker tr(s, DegToRad(30.0));
  EXPECT_NEAR(tr.heading_rad(), DegToRad(30.0), 1e-12);
  tr.UpdateAccelerometer(0.0, Eigen::Vector3d(0, 0, 9.8));
  tr.UpdateGyroscope(0.0, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_NEAR(tr.heading_rad(), DegToRad(30.0), 1e-12);
  OrientationTracker tr2(s, DegToRad(30.0));
  RotateAboutVertical(tr2, 0.5, 2.0);  // +1 rad counter-clockwise
  EXPECT_NEAR(tr2.heading_rad(), DegToRad(30.0) + 1.0, 1e-9);
}

TEST_P(BothModes, HeadingWrapsAndQuaternionStaysUnit) {
  OrientationSettings s;
  s.heading_mode = GetParam();
  OrientationTracker tr(s, 0.0);
  RotateAboutVertical(tr, -2.0, 10.0);  // −20 rad
  EXPECT_NEAR(tr.heading_rad(), WrapAngleRad(-20.0), 1e-7);
  EXPECT_NEAR(tr.q_world_body().norm(), 1.0, 1e-12);
  EXPECT_GT(tr.heading_rad(), -kPi);
  EXPECT_LE(tr.heading_rad(), kPi);
}

INSTANTIATE_TEST_SUITE_P(Modes, BothModes,
                         ::testing::Values(HeadingMode::kQuaternionYaw,
                                           HeadingMode::kVerticalRate));

TEST(OrientationTracker, HeadingIndependentOfPhoneTiltAboutVertical) {
  // Phone pitched 60° (held up): a turn of the person about the world vertical is a rotation
  // about the tilted body axis; both modes must still report it.
  const Quaternion q_world_body(Eigen::AngleAxisd(DegToRad(60.0), Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d g_body = q_world_body.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  const Eigen::Vector3d w_body = q_world_body.conjugate() * Eigen::Vector3d(0, 0, 0.4);
  for (HeadingMode mode : {HeadingMode::kQuaternionYaw, HeadingMode::kVerticalRate}) {
    OrientationSettings s;
    s.heading_mode = mode;
    OrientationTracker tr(s, 0.0);
    for (int i = 0; i <= 250; ++i) {
      const double t = 0.01 * i;
      // Gravity rotates in the body frame only about the vertical: stays constant.
      tr.UpdateAccelerometer(t, g_body);
      tr.UpdateGyroscope(t, w_body);
    }
    EXPECT_NEAR(tr.heading_rad(), 1.0, 1e-6);
  }
}

TEST(OrientationTracker, TiltCorrectionRemovesInitialTiltError) {
  // The attitude window sees a wrong gravity (tilted 10° about x); afterwards the true
  // gravity is flat. With K = 0.5/s the tilt error decays as exp(−K t).
  OrientationSettings s;
  s.tilt_correction_gain_per_s = 0.5;
  s.attitude_window_s = 0.5;
  OrientationTracker tr(s, 0.0);
  const Eigen::Vector3d wrong =
      Eigen::AngleAxisd(0.1745, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, 0, 9.81);
  for (int i = 0; i <= 2000; ++i) {
    const double t = 0.01 * i;
    tr.UpdateAccelerometer(t, t <= 0.5 ? wrong : Eigen::Vector3d(0, 0, 9.81));
    tr.UpdateGyroscope(t, Eigen::Vector3d::Zero());
  }
  const Eigen::Vector3d up_body = tr.q_world_body().conjugate() * Eigen::Vector3d::UnitZ();
  // After 19.5 s at K = 0.5: exp(−9.75)·10° ≈ 0.0006°.
  EXPECT_LT(std::acos(std::min(1.0, up_body.z())), DegToRad(0.01));
}

TEST(OrientationTracker, TiltCorrectionBoundsHeadingErrorFromHorizontalBias) {
  // Uncompensated bias about the body x axis (0.02 rad/s = 1.1 °/s, a raw MEMS gyroscope)
  // tilts the gyro-only estimate; turning about the true vertical then leaks into a heading
  // error (§8.3.2). 12 quarter turns over 144 s.
  const Eigen::Vector3d bias(0.02, 0.0, 0.0);
  auto run = [&](const OrientationSettings& s) {
    OrientationTracker tr(s, 0.0);
    double t = 0.0;
    double truth = 0.0;
    for (int turn = 0; turn < 12; ++turn) {
      for (int i = 0; i < 1000; ++i, t += 0.01) {  // 10 s straight
        tr.UpdateAccelerometer(t, Eigen::Vector3d(0, 0, 9.81));
        tr.UpdateGyroscope(t, bias);
      }
      const double sign = turn % 3 == 2 ? -1.0 : 1.0;
      for (int i = 0; i < 200; ++i, t += 0.01) {  // 2 s turn of ±90°, about the true z
        // Gravity in the body frame does not change under a rotation about the vertical.
        tr.UpdateAccelerometer(t, Eigen::Vector3d(0, 0, 9.81));
        tr.UpdateGyroscope(t, bias + Eigen::Vector3d(0, 0, sign * 0.25 * kPi));
      }
      truth += sign * 0.5 * kPi;
    }
    return std::abs(WrapAngleRad(tr.heading_rad() - WrapAngleRad(truth)));
  };
  const double thesis = run(OrientationSettings::Thesis());
  const double ours = run(OrientationSettings{});
  EXPECT_GT(thesis, DegToRad(10.0));  // measured 17.4°
  EXPECT_LT(ours, DegToRad(1.0));     // measured 0.2°
}

TEST(OrientationTracker, DropsOutOfOrderAndNonFiniteSamples) {
  OrientationTracker tr;
  tr.UpdateGyroscope(1.0, Eigen::Vector3d(0, 0, 1));
  tr.UpdateGyroscope(0.5, Eigen::Vector3d(0, 0, 1));
  tr.UpdateGyroscope(1.0, Eigen::Vector3d(0, 0, 1));
  tr.UpdateGyroscope(1.1, Eigen::Vector3d(0, 0, std::nan("")));
  EXPECT_EQ(tr.dropped_samples(), 3);
  EXPECT_NEAR(tr.heading_rad(), 0.0, 1e-12);
}

TEST(OrientationTracker, MagnetometerAfterWindowIsNoOp) {
  OrientationSettings s;
  s.attitude_window_s = 0.1;
  OrientationTracker tr(s, 0.0);
  tr.UpdateAccelerometer(0.0, Eigen::Vector3d(0, 0, 9.81));
  tr.UpdateMagnetometer(0.0, Eigen::Vector3d(0, 22, -40));
  tr.UpdateAccelerometer(0.2, Eigen::Vector3d(0, 0, 9.81));
  EXPECT_TRUE(tr.attitude_final());
  EXPECT_EQ(tr.attitude_source(), AttitudeSource::kGravityMagnetic);
  const Quaternion before = tr.q_world_body();
  tr.UpdateMagnetometer(0.3, Eigen::Vector3d(22, 0, -40));  // would mean a 90° yaw
  EXPECT_LT(tr.q_world_body().angularDistance(before), 1e-15);
}

TEST(OrientationTracker, RejectsBadSettings) {
  OrientationSettings s;
  s.tilt_correction_gain_per_s = -0.1;
  EXPECT_THROW(OrientationTracker(s, 0.0), std::invalid_argument);
  EXPECT_THROW(OrientationTracker({}, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::nav
