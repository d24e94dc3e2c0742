#include "apmap/locate/grid_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "apmap/locate/ring_kernel.h"
#include "scene.h"

namespace apmap::locate {
namespace {

using testing::BoxMeasurements;
using testing::Scene;

GridEstimatorSettings Settings(GridSearch search, Fusion fusion = Fusion::kSum) {
  GridEstimatorSettings s;
  s.search = search;
  s.rings.fusion = fusion;
  s.margin_m = 15.0;
  return s;
}

TEST(GridEstimator, FindsApInsideWalkedArea) {
  const Scene scene{20.0, 15.0};
  const auto meas = BoxMeasurements(scene, 0, 40, 0, 30, 400, 1);
  for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
    const GridEstimate est = EstimateOnGrid(meas, Settings(GridSearch::kCoarseToFine, f));
    ASSERT_TRUE(est.ok) << est.reason;
    EXPECT_LT(std::hypot(est.x_m - 20.0, est.y_m - 15.0), 3.0);
    EXPECT_GT(est.a_m2, 0.0);
    EXPECT_GE(est.area95_m2, est.a_m2 * 0.5);
  }
}

// The fast kernel agrees with the double reference within 1e-4 of the maximum on every cell.
TEST(RingKernel, FastAgreesWithReferenceEverywhere) {
  const Scene scene{5.0, 40.0};  // at the edge of the walked box
  const auto meas = BoxMeasurements(scene, 0, 30, 0, 40, 300, 2);
  for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
    GridEstimatorSettings s = Settings(GridSearch::kDenseReference, f);
    s.res_m = 1.0;
    const GridEstimate ref = EstimateOnGrid(meas, s);
    s.search = GridSearch::kDenseFast;
    const GridEstimate fast = EstimateOnGrid(meas, s);
    ASSERT_TRUE(ref.ok && fast.ok);
    ASSERT_EQ(ref.grid.values.size(), fast.grid.values.size());
    // kSum: absolute 1e-4 of max G. kLogLikelihood: the posterior exp(L − max L) within 1e-4.
    double worst = 0.0;
    for (std::size_t k = 0; k < ref.grid.values.size(); ++k) {
      const double a = ref.grid.values[k], b = fast.grid.values[k];
      worst = std::max(worst, f == Fusion::kSum ? std::fabs(a - b) / ref.value_max
                                                : std::fabs(std::exp(a - ref.value_max) -
                                                            std::exp(b - fast.value_max)));
    }
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(ref.i, fast.i);
    EXPECT_EQ(ref.j, fast.j);
  }
}

// The batched kernel (several points per pass over the rings, used by the grid searches)
// gives bit for bit the values of one call per point.
TEST(RingKernel, BatchedEqualsOneByOne) {
  const auto meas = BoxMeasurements(Scene{10.0, 12.0}, 0, 30, 0, 25, 3000, 4);  // 12 chunks
  for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
    RingSettings rs;
    rs.fusion = f;
    const RingSet rings = BuildRings(meas, rs, -5.0, -5.0);
    std::vector<double> xs, ys;
    for (int k = 0; k < 37; ++k) {
      xs.push_back(1.3 * k - 3.0);
      ys.push_back(40.0 - 0.7 * k);
    }
    std::vector<double> values(xs.size());
    EvaluateFastPoints(rings, xs, ys, values);
    for (std::size_t k = 0; k < xs.size(); ++k) {
      EXPECT_EQ(values[k], EvaluateFast(rings, xs[k], ys[k])) << k;
    }
  }
}

// Coarse-to-fine returns exactly the cell and A of the dense fast grid, and the dense
// reference's cell; A differs from the reference only by cells tied with the threshold.
TEST(GridEstimator, CoarseToFineEqualsDense) {
  const Scene scenes[] = {{20.0, 15.0}, {0.0, 30.0}, {-40.0, 70.0}};  // inside, edge, far out
  unsigned seed = 10;
  for (const Scene& scene : scenes) {
    const auto meas = BoxMeasurements(scene, 0, 40, 0, 30, 250, seed++);
    for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
      const GridEstimate c2f = EstimateOnGrid(meas, Settings(GridSearch::kCoarseToFine, f));
      const GridEstimate fast = EstimateOnGrid(meas, Settings(GridSearch::kDenseFast, f));
      const GridEstimate ref = EstimateOnGrid(meas, Settings(GridSearch::kDenseReference, f));
      ASSERT_TRUE(c2f.ok && fast.ok && ref.ok);
      EXPECT_EQ(c2f.i, fast.i);
      EXPECT_EQ(c2f.j, fast.j);
      EXPECT_EQ(c2f.a_m2, fast.a_m2);
      EXPECT_EQ(c2f.i, ref.i);
      EXPECT_EQ(c2f.j, ref.j);
      const double thr = f == Fusion::kSum ? 0.75 * ref.value_max : ref.value_max + std::log(0.75);
      std::size_t near_threshold = 0;
      for (double v : ref.grid.values) {
        if (std::fabs(v - thr) <= 1e-4 * std::fabs(ref.value_max)) ++near_threshold;
      }
      EXPECT_LE(std::fabs(c2f.a_m2 - ref.a_m2), static_cast<double>(near_threshold) * 0.25 + 1e-9);
      EXPECT_LT(c2f.cells_evaluated, fast.cells_evaluated / 3);
      EXPECT_NEAR(c2f.area95_m2, fast.area95_m2, 0.15 * fast.area95_m2 + 5.0);
    }
  }
}

TEST(GridEstimator, AOnHandBuiltGrid) {
  Grid grid;
  grid.spec = GridSpec{0.0, 0.0, 0.5, 4, 3};
  grid.values = {0.1,  0.5,  0.74,  0.2,  //
                 0.75, 1.0,  0.8,   0.0,  //
                 0.3,  0.76, 0.749, 0.1};
  const GridEstimate est = SummariseGrid(grid, Fusion::kSum, 0.75, 0.95);
  ASSERT_TRUE(est.ok);
  EXPECT_EQ(est.i, 1);
  EXPECT_EQ(est.j, 1);
  EXPECT_DOUBLE_EQ(est.a_m2, 4 * 0.25);  // 0.75, 1.0, 0.8, 0.76
  // Mass 6.0; 95 % = 5.7 needs the 9 largest cells (cumulative 5.749 after 9 of them).
  EXPECT_DOUBLE_EQ(est.area95_m2, 9 * 0.25);
}

TEST(GridEstimator, InvariantUnderTranslation) {
  const Scene scene{12.0, 9.0};
  auto meas = BoxMeasurements(scene, 0, 30, 0, 20, 200, 5);
  const GridEstimate a = EstimateOnGrid(meas, Settings(GridSearch::kCoarseToFine));
  for (auto& m : meas) {
    m.x_m += 5000.5;
    m.y_m -= 1234.0;
  }
  const GridEstimate b = EstimateOnGrid(meas, Settings(GridSearch::kCoarseToFine));
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NEAR(b.x_m - 5000.5, a.x_m, 1e-9);
  EXPECT_NEAR(b.y_m + 1234.0, a.y_m, 1e-9);
  EXPECT_NEAR(b.a_m2, a.a_m2, 0.25 * 2);
}

TEST(GridEstimator, DegenerateInputs) {
  EXPECT_FALSE(EstimateOnGrid(std::span<const Reading>{}, Settings(GridSearch::kCoarseToFine)).ok);
  const Scene scene{0.0, 0.0};
  const auto one = BoxMeasurements(scene, 1, 2, 1, 2, 1, 3);
  const GridEstimate est = EstimateOnGrid(one, Settings(GridSearch::kCoarseToFine));
  ASSERT_TRUE(est.ok);  // one ring: a circle of maxima, A large
  EXPECT_GT(est.a_m2, 10.0);
  GridEstimatorSettings s = Settings(GridSearch::kCoarseToFine);
  s.max_cells = 100;
  EXPECT_FALSE(EstimateOnGrid(one, s).ok);
  s.res_m = -1.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::locate
