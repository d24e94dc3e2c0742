// Survey mode: the pinned path passes exactly through the waypoints; a segment with a heading
// and a step-length error is corrected completely; e grows with the distance from the nearest
// waypoint.
#include "apmap/nav/waypoint_pinning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace apmap::nav {
namespace {

TruthPoint Waypoint(double t, double x, double y) {
  TruthPoint p;
  p.t_s = t;
  p.x_m = x;
  p.y_m = y;
  return p;
}

// Truth: (0,0) at 0 s → (10,0) at 10 s → (10,10) at 20 s, 1 m/s. Dead reckoning: 0.9 of the
// length and 10° rotated on the first leg, a 2 m offset and the right direction on the second.
struct Fixture {
  std::vector<TruthPoint> truth = {Waypoint(0, 0, 0), Waypoint(10, 10, 0), Waypoint(20, 10, 10)};
  std::vector<TimedPosition> trajectory;
  Fixture() {
    const double a = 10.0 * 3.14159265358979323846 / 180.0;
    for (int k = 0; k <= 10; ++k) {
      const double d = 0.9 * k;
      trajectory.push_back({static_cast<double>(k), d * std::cos(a), d * std::sin(a)});
    }
    const Eigen::Vector2d end1(9.0 * std::cos(a), 9.0 * std::sin(a));
    for (int k = 1; k <= 10; ++k) trajectory.push_back({10.0 + k, end1.x() + 2.0, end1.y() + k});
  }
  Eigen::Vector2d TrueAt(double t) const {
    return t <= 10 ? Eigen::Vector2d(t, 0) : Eigen::Vector2d(10, t - 10);
  }
};

TEST(WaypointPinning, PassesExactlyThroughTheWaypoints) {
  const Fixture f;
  const WaypointPinning pin(f.trajectory, f.truth);
  ASSERT_TRUE(pin.usable());
  for (const TruthPoint& w : f.truth) {
    // p̂(t_j) interpolated at the waypoint time
    const auto it = std::find_if(f.trajectory.begin(), f.trajectory.end(),
                                 [&](const TimedPosition& p) { return p.t_s == w.t_s; });
    const Eigen::Vector2d q = pin.Apply(w.t_s, {it->x_m, it->y_m});
    EXPECT_NEAR(q.x(), w.x_m, 1e-9);
    EXPECT_NEAR(q.y(), w.y_m, 1e-9);
    EXPECT_NEAR(pin.ErrorM(w.t_s, q), 0.0, 1e-12);  // c < 0: e = max(0, c) = 0 on a waypoint
  }
}

// The first leg is a pure similarity of the truth, so every point on it lands on the truth.
TEST(WaypointPinning, RemovesAHeadingAndStepLengthError) {
  const Fixture f;
  const WaypointPinning pin(f.trajectory, f.truth);
  for (int k = 0; k <= 10; ++k) {
    const TimedPosition& p = f.trajectory[static_cast<std::size_t>(k)];
    const Eigen::Vector2d q = pin.Apply(p.t_s, {p.x_m, p.y_m});
    EXPECT_NEAR((q - f.TrueAt(p.t_s)).norm(), 0.0, 1e-9) << "t = " << p.t_s;
  }
}

TEST(WaypointPinning, ErrorGrowsWithDistanceFromTheNearestWaypoint) {
  const Fixture f;
  const WaypointPinning pin(f.trajectory, f.truth);
  const ErrorModel m;
  // 5 s and 5 m from the waypoints at 0 and 10 s: e = c + 5 k1 + 5 k2.
  EXPECT_NEAR(pin.ErrorM(5.0, {5.0, 0.0}), m.c_m + 5.0 * m.k1_mps + 5.0 * m.k2, 1e-12);
  // Nearest in time: at 12 s the waypoint of 10 s, 2 s and 2 m away.
  EXPECT_NEAR(pin.ErrorM(12.0, {10.0, 2.0}), m.ErrorM(2.0, 2.0), 1e-12);
  // After the last waypoint the error grows again from it.
  EXPECT_NEAR(pin.ErrorM(30.0, {10.0, 20.0}), m.ErrorM(10.0, 10.0), 1e-12);
}

TEST(WaypointPinning, MeasurementsAndStepsAreMoved) {
  const Fixture f;
  const WaypointPinning pin(f.trajectory, f.truth);
  std::vector<TrajectoryPoint> steps(1);
  steps[0].t_s = 5.0;
  steps[0].position_m = {f.trajectory[5].x_m, f.trajectory[5].y_m};
  std::vector<Measurement> meas(1);
  meas[0].t_s = 5.0;
  meas[0].x_m = f.trajectory[5].x_m;
  meas[0].y_m = f.trajectory[5].y_m;
  PinToWaypoints(pin, steps, meas);
  EXPECT_NEAR(steps[0].position_m.x(), 5.0, 1e-9);
  EXPECT_NEAR(meas[0].x_m, 5.0, 1e-9);
  EXPECT_NEAR(meas[0].y_m, 0.0, 1e-9);
  EXPECT_NEAR(meas[0].e_m, steps[0].error_m, 1e-12);
}

// Standing still between two waypoints (no dead-reckoned motion): the offset is blended in
// time, still ending on both waypoints; before the first and after the last: translated.
TEST(WaypointPinning, DegenerateSegmentBlendsTheOffset) {
  const std::vector<TimedPosition> still = {{0, 0, 0}, {10, 0.1, 0}};
  const std::vector<TruthPoint> truth = {Waypoint(0, 0, 0), Waypoint(10, 4, 0)};
  const WaypointPinning pin(still, truth);
  EXPECT_NEAR(pin.Apply(10.0, {0.1, 0.0}).x(), 4.0, 1e-12);
  EXPECT_NEAR(pin.Apply(5.0, {0.05, 0.0}).x(), 0.05 + 0.5 * 3.9, 1e-12);
  EXPECT_NEAR(pin.Apply(-1.0, {0.0, 0.0}).x(), 0.0, 1e-12);
  EXPECT_NEAR(pin.Apply(20.0, {0.1, 0.0}).x(), 4.0, 1e-12);
}

TEST(WaypointPinning, NothingToPinIsTheIdentity) {
  const WaypointPinning pin({}, {});
  EXPECT_FALSE(pin.usable());
  EXPECT_EQ(pin.Apply(1.0, {2.0, 3.0}), Eigen::Vector2d(2.0, 3.0));
  WaypointPinningSettings bad;
  bad.max_scale = 1.0;
  EXPECT_THROW(WaypointPinning({}, {}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::nav
