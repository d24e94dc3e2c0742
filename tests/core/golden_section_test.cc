#include "apmap/core/golden_section.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace apmap {
namespace {

// (x − 0.7)² on [0.4, 1.2]: the bracket after 20 iterations is 0.8·0.618^20 ≈ 5.4e-5 wide.
TEST(GoldenSection, FindsTheMinimumOfAParabola) {
  const GoldenSectionResult r =
      MinimizeGoldenSection([](double x) { return (x - 0.7) * (x - 0.7); }, 0.4, 1.2, 20);
  EXPECT_NEAR(r.x, 0.7, 3e-5);
  EXPECT_EQ(r.evaluations, 22);
}

// A minimum at the interval's end: the bracket closes on it.
TEST(GoldenSection, MinimumAtTheLowerEnd) {
  const GoldenSectionResult r = MinimizeGoldenSection([](double x) { return x; }, 0.4, 1.2, 20);
  EXPECT_NEAR(r.x, 0.4, 5.4e-5);
  EXPECT_GT(r.x, 0.4);
}

// |x − 2| is not smooth: golden section needs only unimodality.
TEST(GoldenSection, KinkedFunction) {
  const GoldenSectionResult r =
      MinimizeGoldenSection([](double x) { return std::abs(x - 2.0); }, 0.0, 5.0, 40);
  EXPECT_NEAR(r.x, 2.0, 1e-6);
}

TEST(GoldenSection, ProgressCountsEvaluationsBeforeEach) {
  std::vector<int> seen;
  int calls = 0;
  const GoldenSectionResult r = MinimizeGoldenSection(
      [&](double x) {
        ++calls;
        return x * x;
      },
      -1.0, 1.0, 3, [&](int done) { seen.push_back(done); });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(r.evaluations, 5);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace apmap
