// The per-device step-length fit recovers a synthetic walker's true step length.
#include "apmap/nav/step_length_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_walk.h"

namespace apmap::nav {
namespace {

RecordedWalk Straight(double step_length_m, int steps, const std::string& device) {
  testing::SyntheticWalkSettings ws;
  ws.step_length_m = step_length_m;
  ws.segments = {{steps, 0.0}};
  const testing::SyntheticWalk w = GenerateWalk(ws);
  return {"synthetic", w.accel, w.gyro, {}, {}, w.truth, {}, device};
}

// Constant model: s* = truth length / steps. Walks of device "a" step 0.8 m, of "b" 0.6 m; each
// walk gets the length of the *other* walks of its device.
TEST(StepLengthCalibration, LeaveOneOutPerDevice) {
  const std::vector<RecordedWalk> walks = {Straight(0.8, 30, "a"), Straight(0.8, 40, "a"),
                                           Straight(0.6, 30, "b"), Straight(0.6, 35, "b")};
  NavigatorSettings settings;
  settings.tracker.step_length.model = StepLengthSettings::Model::kConstant;
  const std::vector<double> s = LeaveOneOutStepScales(walks, settings);
  ASSERT_EQ(s.size(), 4u);
  // The detector may miss or add a step at the ends of a walk: within 5 %.
  EXPECT_NEAR(s[0], 0.8, 0.04);
  EXPECT_NEAR(s[1], 0.8, 0.04);
  EXPECT_NEAR(s[2], 0.6, 0.03);
  EXPECT_NEAR(s[3], 0.6, 0.03);
  EXPECT_DOUBLE_EQ(WithStepScale(settings, 0.7).tracker.step_length.constant_m, 0.7);
}

TEST(StepLengthCalibration, NoModelLengthIsNaN) {
  EXPECT_TRUE(std::isnan(StepScale({})));
  EXPECT_DOUBLE_EQ(StepScale({10.0, 8.0}), 1.25);
}

}  // namespace
}  // namespace apmap::nav
