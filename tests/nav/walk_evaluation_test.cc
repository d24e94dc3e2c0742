#include "apmap/nav/walk_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "apmap/nav/step_length_fit.h"
#include "synthetic_walk.h"

namespace apmap::nav {
namespace {

WalkEvaluation WithErrors(const std::vector<double>& errors_m) {
  WalkEvaluation w;
  for (const double e : errors_m) {
    PositionErrorSample s;
    s.error_m = e;
    w.evaluation.errors.push_back(s);
  }
  return w;
}

// Pooled over {3, 4} and {0}: sorted 0, 3, 4 → median 3, p90 = 3 + 0.8·(4 − 3) = 3.8,
// ATE = sqrt((9 + 16 + 0)/3).
TEST(PoolTrackErrors, KnownAnswer) {
  const PooledTrackError p = PoolTrackErrors({WithErrors({3.0, 4.0}), WithErrors({0.0})});
  EXPECT_EQ(p.points, 3u);
  EXPECT_DOUBLE_EQ(p.median_m, 3.0);
  EXPECT_DOUBLE_EQ(p.p90_m, 3.8);
  EXPECT_DOUBLE_EQ(p.max_m, 4.0);
  EXPECT_DOUBLE_EQ(p.ate_m, std::sqrt(25.0 / 3.0));
  EXPECT_EQ(PooledErrors({WithErrors({3.0, 4.0}), WithErrors({0.0})}),
            (std::vector<double>{3.0, 4.0, 0.0}));
}

TEST(PoolTrackErrors, NoPoints) {
  const PooledTrackError p = PoolTrackErrors({WithErrors({})});
  EXPECT_EQ(p.points, 0u);
  EXPECT_TRUE(std::isnan(p.median_m));
  EXPECT_EQ(p.max_m, 0.0);
  EXPECT_EQ(p.ate_m, 0.0);
}

RecordedWalk Recorded(const testing::SyntheticWalk& walk) {
  return {"synthetic", walk.accel, walk.gyro, {}, {}, walk.truth, {}, ""};
}

// A straight synthetic walk from (3, 4) heading 30°: the replay starts at the first truth point
// with the heading to the second one, so the error stays below a step (true 0.7 m steps, the
// default constant 0.7 m).
TEST(EvaluateWalks, StartsFromTheTruthAndFollowsIt) {
  testing::SyntheticWalkSettings ws;
  ws.start_m = {3.0, 4.0};
  ws.start_heading_rad = 0.5235987755982988;
  ws.step_length_m = 0.7;
  ws.segments = {{30, 0.0}};
  const testing::SyntheticWalk walk = GenerateWalk(ws);
  NavigatorSettings settings;
  settings.tracker.step_length.model = StepLengthSettings::Model::kConstant;
  settings.tracker.step_length.constant_m = 0.7;
  const std::vector<WalkEvaluation> r = EvaluateWalks({Recorded(walk)}, settings);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_DOUBLE_EQ(r[0].trajectory.front().x_m, 3.0);
  EXPECT_DOUBLE_EQ(r[0].trajectory.front().y_m, 4.0);
  EXPECT_EQ(r[0].evaluation.errors.size(), walk.truth.size());
  EXPECT_LT(r[0].evaluation.max_m, 0.7);
  const ErrorModelFit fit = FitErrorModelOverWalks(r);
  EXPECT_EQ(fit.samples, static_cast<int>(walk.truth.size()));
}

// The fit recovers the synthetic walker's true step length (the median error is smallest
// there); 2 + 20 evaluations.
class StepLengthFitTest : public ::testing::TestWithParam<double> {};

TEST_P(StepLengthFitTest, RecoversTheTrueStepLength) {
  testing::SyntheticWalkSettings ws;
  ws.step_length_m = GetParam();
  ws.segments = {{40, 0.0}};
  const std::vector<RecordedWalk> walks = {Recorded(GenerateWalk(ws))};
  int progress_calls = 0;
  const StepLengthFit fit =
      FitConstantStepLength(walks, NavigatorSettings{}, {}, [&](int) { ++progress_calls; });
  EXPECT_NEAR(fit.step_length_m, GetParam(), 0.02);
  EXPECT_EQ(fit.evaluations, 22);
  EXPECT_EQ(progress_calls, 22);
}

INSTANTIATE_TEST_SUITE_P(TrueLengths, StepLengthFitTest, ::testing::Values(0.6, 0.8, 1.0));

}  // namespace
}  // namespace apmap::nav
