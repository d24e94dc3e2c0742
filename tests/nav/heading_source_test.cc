// Heading sources of the orientation tracker (rotation vector, relative and absolute) and the
// map-rotation estimate, with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "apmap/core/units.h"
#include "apmap/nav/map_rotation.h"
#include "apmap/nav/orientation_tracker.h"

namespace apmap::nav {
namespace {

// Android rotation vector of a phone lying flat, turned by yaw ψ about the vertical.
Eigen::Vector3d FlatRotationVector(double yaw_rad) { return {0.0, 0.0, std::sin(yaw_rad / 2.0)}; }

OrientationSettings RotationVectorSettings() {
  OrientationSettings s;
  s.heading_source = HeadingSource::kRotationVector;
  return s;
}

// Relative: α(t) = α0 + ψ(t) − ψ(t_ref): the first sample (ψ = 0.2) maps to α0 = 1.0 and a
// turn of 0.7 rad to 1.7; the gyroscope (not turning) is ignored once the rotation vector runs.
TEST(HeadingSource, RotationVectorRelativeToTheStartHeading) {
  OrientationTracker t(RotationVectorSettings(), 1.0);
  EXPECT_FALSE(t.absolute_source_active());
  t.UpdateGyroscope(0.0, Eigen::Vector3d::Zero());
  t.UpdateAccelerometer(0.0, {0.0, 0.0, 9.81});
  t.UpdateRotationVector(0.0, FlatRotationVector(0.2));
  EXPECT_TRUE(t.absolute_source_active());
  EXPECT_NEAR(t.heading_rad(), 1.0, 1e-12);
  t.UpdateGyroscope(0.5, Eigen::Vector3d::Zero());
  t.UpdateRotationVector(0.5, FlatRotationVector(0.9));
  EXPECT_NEAR(t.heading_rad(), 1.7, 1e-9);
  t.UpdateRotationVector(1.0, FlatRotationVector(0.2 - 3.0));  // wraps
  EXPECT_NEAR(t.heading_rad(), WrapAngleRad(1.0 - 3.0), 1e-9);
}

// Absolute: α = ψ_y − θ: body y turned 0.5 rad counter-clockwise from magnetic north, the map's
// north 0.1 rad counter-clockwise from magnetic north → 0.4 rad in the map; α0 is not used.
TEST(HeadingSource, RotationVectorAbsoluteWithMapRotation) {
  OrientationSettings s = RotationVectorSettings();
  s.heading_reference = HeadingReference::kAbsolute;
  s.local_rotation_rad = 0.1;
  OrientationTracker t(s, 2.5);
  EXPECT_NEAR(t.heading_rad(), 2.5, 1e-12);  // no rotation vector yet: the gyroscope's
  t.UpdateRotationVector(0.0, FlatRotationVector(0.5));
  EXPECT_NEAR(t.heading_rad(), 0.4, 1e-9);
}

// Absolute start: the start heading from the rotation vector (0.5 − θ = 0.4 rad), then the
// gyroscope carries it — a later, wrong rotation vector (a disturbed field) has no effect.
TEST(HeadingSource, AbsoluteStartThenGyroscope) {
  OrientationSettings s = RotationVectorSettings();
  s.heading_reference = HeadingReference::kAbsoluteStart;
  s.local_rotation_rad = 0.1;
  s.absolute_start_window_s = 0.0;  // the first sample alone
  OrientationTracker t(s, 2.0);
  t.UpdateAccelerometer(0.0, {0.0, 0.0, 9.81});
  t.UpdateGyroscope(0.0, {0.0, 0.0, 1.0});
  t.UpdateRotationVector(0.0, FlatRotationVector(0.5));
  EXPECT_NEAR(t.heading_rad(), 0.4, 1e-9);
  for (int k = 1; k <= 50; ++k) {  // 0.5 s at 1 rad/s about the vertical
    t.UpdateGyroscope(0.01 * k, {0.0, 0.0, 1.0});
    t.UpdateRotationVector(0.01 * k, FlatRotationVector(2.0));
  }
  EXPECT_NEAR(t.heading_rad(), 0.9, 1e-6);
}

TEST(HeadingSource, ImpossibleRotationVectorIsDropped) {
  OrientationTracker t(RotationVectorSettings(), 0.0);
  t.UpdateRotationVector(0.0, {0.9, 0.9, 0.0});  // |v| = 1.27 > 1
  t.UpdateRotationVector(0.1, {std::nan(""), 0.0, 0.0});
  EXPECT_EQ(t.dropped_samples(), 2);
  EXPECT_FALSE(t.absolute_source_active());
}

TEST(HeadingSource, SettingsAreValidated) {
  OrientationSettings s;
  s.heading_source = static_cast<HeadingSource>(7);
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = OrientationSettings{};
  s.local_rotation_rad = std::nan("");
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = OrientationSettings{};
  s.ahrs.recovery_s = 0.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

// A walk whose estimate is its truth rotated by rot about the start: every segment says θ = rot.
WalkEvaluation RotatedWalk(double rot_rad) {
  WalkEvaluation w;
  const Eigen::Vector2d pts[] = {{0, 0}, {10, 0}, {10, 8}, {0, 8}, {0, 1}};
  const Eigen::Rotation2Dd r(rot_rad);
  for (const auto& p : pts) {
    PositionErrorSample s;
    s.truth_m = p;
    s.estimate_m = r * p;
    w.evaluation.errors.push_back(s);
  }
  return w;
}

TEST(MapRotation, KnownRotationAndLeaveOneOut) {
  const MapRotationSums one = MapRotationSumsOf(RotatedWalk(0.05));
  EXPECT_EQ(one.segments, 4);
  EXPECT_NEAR(MapRotationRad(one), 0.05, 1e-12);
  // Segments 10, 8, 10, 7 m: with a 9 m minimum only the two 10 m ones count.
  EXPECT_EQ(MapRotationSumsOf(RotatedWalk(0.05), 9.0).segments, 2);
  const std::vector<double> loo =
      LeaveOneOutRotations({RotatedWalk(0.05), RotatedWalk(0.05), RotatedWalk(0.5)});
  ASSERT_EQ(loo.size(), 3u);
  EXPECT_NEAR(loo[2], 0.05, 1e-12);    // the other two agree
  EXPECT_GT(loo[0], 0.05 + 0.1);       // pulled by the 0.5 rad walk
  EXPECT_EQ(MapRotationRad({}), 0.0);  // no segment: 0
}

}  // namespace
}  // namespace apmap::nav
