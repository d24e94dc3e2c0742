#include "apmap/position/scan_evaluation.h"

#include <gtest/gtest.h>

#include <random>

#include "position/scene.h"

namespace apmap::position {
namespace {

TEST(InterpolateTruth, LinearInTimeAndNothingOutside) {
  const std::vector<TruthPoint> truth = {{10.0, 0.0, 0.0}, {20.0, 10.0, 20.0}, {30.0, 10.0, 0.0}};
  EXPECT_FALSE(InterpolateTruth(truth, 9.99).has_value());
  EXPECT_FALSE(InterpolateTruth(truth, 30.01).has_value());
  const auto a = InterpolateTruth(truth, 12.5);
  ASSERT_TRUE(a.has_value());
  EXPECT_DOUBLE_EQ(a->x_m, 2.5);
  EXPECT_DOUBLE_EQ(a->y_m, 5.0);
  EXPECT_DOUBLE_EQ(InterpolateTruth(truth, 10.0)->x_m, 0.0);
  EXPECT_DOUBLE_EQ(InterpolateTruth(truth, 25.0)->y_m, 10.0);
  EXPECT_DOUBLE_EQ(InterpolateTruth(truth, 30.0)->y_m, 0.0);
}

// A simulated walk along y = 20 m: scans outside the truth span and without map APs are
// counted, not scored; the summary is over the scored ones.
TEST(EvaluateScans, ScoresScansInsideTheTruthSpan) {
  const auto world = testing::GridAps(6, 3, 15.0);
  const ApMap map(testing::MapOf(world, 2.448, false));
  const std::vector<TruthPoint> truth = {{0.0, 5.0, 20.0}, {60.0, 80.0, 20.0}};
  std::mt19937 rng(31);
  std::vector<Scan> scans;
  for (int k = -2; k <= 62; k += 2) {
    const double x = 5.0 + 75.0 * k / 60.0;
    Scan s = testing::SimulateCorrelated(world, x, 20.0, 0, rng);
    s.t_s = k;
    scans.push_back(s);
  }
  scans.push_back(Scan{30.0, {{"0a:00:00:00:00:09", "", -40.0, 0.0, 0.0}}});
  const WalkScanEvaluation ev = EvaluateScans(map, scans, truth);
  EXPECT_EQ(ev.outside_truth, 2u);
  EXPECT_EQ(ev.no_fix, 1u);
  ASSERT_EQ(ev.fixes.size(), 31u);
  const ErrorSummary s = Summarise(ev.fixes);
  EXPECT_EQ(s.points, 31u);
  EXPECT_LT(s.median_m, 4.0);
  EXPECT_GE(s.p90_m, s.median_m);
  EXPECT_GT(s.coverage, 0.85);
}

}  // namespace
}  // namespace apmap::position
