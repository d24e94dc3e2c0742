#include "apmap/imu/still_window.h"

#include <gtest/gtest.h>

#include <vector>

#include "apmap/imu/drift_curve_at.h"

namespace apmap::imu {
namespace {

std::vector<Vec3Sample> At(const std::vector<double>& times) {
  std::vector<Vec3Sample> out;
  for (const double t : times) out.push_back({t, Eigen::Vector3d::Zero()});
  return out;
}

TEST(StillWindow, LeadingSamplesWithinTheWindow) {
  const std::vector<Vec3Sample> s = At({10.0, 10.5, 11.0, 11.5, 12.0});
  EXPECT_EQ(StillWindow(s, 1.0).size(), 3u);  // 10, 10.5, 11 (inclusive)
  EXPECT_EQ(StillWindow(s, 0.0).size(), 1u);
  EXPECT_EQ(StillWindow(s, 100.0).size(), 5u);
  EXPECT_EQ(StillWindow(s, -1.0).size(), 0u);
  EXPECT_TRUE(StillWindow({}, 1.0).empty());
}

TEST(MeanDriftAt, FirstPointAtOrAfterTheTime) {
  DriftCurve c;
  c.t_s = {0.5, 1.0, 1.5};
  c.mean_drift_m = {1.0, 2.0, 3.0};
  EXPECT_EQ(MeanDriftAt(c, 1.0), 2.0);
  EXPECT_EQ(MeanDriftAt(c, 1.0 + 1e-12), 2.0);  // within 1 ns
  EXPECT_EQ(MeanDriftAt(c, 1.1), 3.0);
  EXPECT_EQ(MeanDriftAt(c, 0.0), 1.0);
  EXPECT_EQ(MeanDriftAt(c, 99.0), 3.0);  // after the end: the last point
  EXPECT_EQ(MeanDriftAt(DriftCurve{}, 1.0), 0.0);
}

}  // namespace
}  // namespace apmap::imu
