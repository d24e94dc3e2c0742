// EstimateOnGrid with several threads (grid_estimator.h, "Threads"): every result field is
// bit-identical to one thread, in all three search modes and both fusions, on seeded scenes
// of a few thousand measurements; the workers' ring evaluations reach the caller's counter;
// small problems stay on the calling thread.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "apmap/locate/grid_estimator.h"
#include "apmap/locate/ring_kernel.h"
#include "scene.h"

namespace apmap::locate {
namespace {

using testing::BoxMeasurements;
using testing::Scene;

constexpr int kThreadCounts[] = {1, 2, 3, 7};

GridEstimatorSettings Settings(GridSearch search, Fusion fusion, int threads) {
  GridEstimatorSettings s;
  s.search = search;
  s.rings.fusion = fusion;
  s.margin_m = 15.0;
  s.threads = threads;
  s.min_parallel_evaluations = 0;  // these scenes are small: force the threads
  return s;
}

struct Counted {
  GridEstimate est;
  unsigned long long evaluations = 0;  // RingEvaluationCounter of the calling thread
};

Counted Estimate(const std::vector<Measurement>& meas, const GridEstimatorSettings& s) {
  const unsigned long long before = RingEvaluationCounter();
  Counted run{EstimateOnGrid(meas, s), 0};
  run.evaluations = RingEvaluationCounter() - before;
  return run;
}

// Exact equality of everything but the counters (doubles compared with ==, not NEAR).
void ExpectIdentical(const GridEstimate& a, const GridEstimate& b) {
  ASSERT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.x_m, b.x_m);
  EXPECT_EQ(a.y_m, b.y_m);
  EXPECT_EQ(a.value_max, b.value_max);
  EXPECT_EQ(a.a_m2, b.a_m2);
  EXPECT_EQ(a.area95_m2, b.area95_m2);
  EXPECT_EQ(a.r95_m, b.r95_m);
  EXPECT_EQ(a.cells_evaluated, b.cells_evaluated);
  ASSERT_EQ(a.grid.values.size(), b.grid.values.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.grid.values.size(); ++k) {
    if (a.grid.values[k] != b.grid.values[k]) ++differing;
  }
  EXPECT_EQ(differing, 0u) << "of " << a.grid.values.size() << " cells";
}

// AP inside, on the edge of and far outside the walked box: different pruning patterns.
const Scene kScenes[] = {{30.0, 25.0}, {0.0, 50.0}, {-40.0, 90.0}};

// The coarse-to-fine search (the locator's default): cell, A, credible region and the
// evaluated cells do not depend on the thread count.
TEST(GridThreads, CoarseToFineIdenticalForAnyThreadCount) {
  unsigned seed = 40;
  for (Scene scene : kScenes) {
    scene.e_m = 2.0;
    const auto meas = BoxMeasurements(scene, 0, 60, 0, 50, 4000, seed++);
    for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
      const Counted one = Estimate(meas, Settings(GridSearch::kCoarseToFine, f, 1));
      ASSERT_TRUE(one.est.ok) << one.est.reason;
      EXPECT_EQ(one.est.threads_used, 1);
      for (int threads : kThreadCounts) {
        SCOPED_TRACE(::testing::Message()
                     << "AP (" << scene.ap_x_m << ", " << scene.ap_y_m << "), fusion "
                     << static_cast<int>(f) << ", " << threads << " threads");
        const Counted many = Estimate(meas, Settings(GridSearch::kCoarseToFine, f, threads));
        EXPECT_EQ(many.est.threads_used, threads);
        ExpectIdentical(one.est, many.est);
        // Workers' evaluations are counted; speculation can only add to the serial work.
        EXPECT_GE(many.evaluations, one.evaluations);
        if (threads == 1) {
          EXPECT_EQ(many.evaluations, one.evaluations);
        }
        EXPECT_LT(many.evaluations, one.evaluations + one.evaluations / 2);
      }
    }
  }
}

// Dense fast grid (the heat-map path): every cell value is identical, so is the summary, and
// the work is exactly cells × rings however it is shared out.
TEST(GridThreads, DenseFastGridIdenticalForAnyThreadCount) {
  const auto meas = BoxMeasurements(kScenes[0], 0, 60, 0, 50, 3000, 50);
  for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
    const Counted one = Estimate(meas, Settings(GridSearch::kDenseFast, f, 1));
    ASSERT_TRUE(one.est.ok);
    ASSERT_GT(one.est.grid.values.size(), 20'000u);
    for (int threads : kThreadCounts) {
      SCOPED_TRACE(::testing::Message() << threads << " threads");
      const Counted many = Estimate(meas, Settings(GridSearch::kDenseFast, f, threads));
      EXPECT_EQ(many.est.threads_used, threads);
      ExpectIdentical(one.est, many.est);
      EXPECT_EQ(many.evaluations, one.evaluations);
    }
  }
}

// keep_grid (what `locate --keep-grids` asks for) takes the dense fast path with threads.
TEST(GridThreads, KeepGridIdenticalForAnyThreadCount) {
  const auto meas = BoxMeasurements(kScenes[1], 0, 60, 0, 50, 2000, 51);
  GridEstimatorSettings s = Settings(GridSearch::kCoarseToFine, Fusion::kSum, 1);
  s.keep_grid = true;
  const GridEstimate one = EstimateOnGrid(meas, s);
  s.threads = 3;
  const GridEstimate three = EstimateOnGrid(meas, s);
  EXPECT_EQ(three.threads_used, 3);
  ExpectIdentical(one, three);
}

// Dense double reference, 1 m cells to keep the test short.
TEST(GridThreads, DenseReferenceGridIdenticalForAnyThreadCount) {
  const auto meas = BoxMeasurements(kScenes[2], 0, 60, 0, 50, 2000, 52);
  for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
    GridEstimatorSettings s = Settings(GridSearch::kDenseReference, f, 1);
    s.res_m = 1.0;
    const GridEstimate one = EstimateOnGrid(meas, s);
    ASSERT_TRUE(one.ok);
    for (int threads : kThreadCounts) {
      SCOPED_TRACE(::testing::Message() << threads << " threads");
      s.threads = threads;
      const GridEstimate many = EstimateOnGrid(meas, s);
      EXPECT_EQ(many.threads_used, threads);
      ExpectIdentical(one, many);
    }
  }
}

// A tiny scene with 8 threads: below the default threshold nothing is started; forced, the
// threads outnumber the top-level blocks and rows but the result is still the serial one.
TEST(GridThreads, TinySceneWithEightThreads) {
  const auto meas = BoxMeasurements(Scene{2.0, 1.0}, 0, 4, 0, 3, 5, 53);
  for (GridSearch mode :
       {GridSearch::kCoarseToFine, GridSearch::kDenseFast, GridSearch::kDenseReference}) {
    SCOPED_TRACE(::testing::Message() << "mode " << static_cast<int>(mode));
    GridEstimatorSettings s = Settings(mode, Fusion::kSum, 1);
    s.margin_m = 1.0;  // 12 × 10 cells: a single top-level block
    s.min_parallel_evaluations = GridEstimatorSettings{}.min_parallel_evaluations;
    const GridEstimate one = EstimateOnGrid(meas, s);
    ASSERT_TRUE(one.ok) << one.reason;
    s.threads = 8;
    const GridEstimate eight = EstimateOnGrid(meas, s);
    EXPECT_EQ(eight.threads_used, 1);  // below the threshold
    ExpectIdentical(one, eight);
    s.min_parallel_evaluations = 0;
    const GridEstimate forced = EstimateOnGrid(meas, s);
    EXPECT_GE(forced.threads_used, 1);
    EXPECT_LE(forced.threads_used, 8);
    ExpectIdentical(one, forced);
  }
  // One measurement, and none.
  GridEstimatorSettings s = Settings(GridSearch::kCoarseToFine, Fusion::kSum, 8);
  const std::vector<Measurement> single(meas.begin(), meas.begin() + 1);
  const GridEstimate one_ring = EstimateOnGrid(single, s);
  s.threads = 1;
  ExpectIdentical(EstimateOnGrid(single, s), one_ring);
  s.threads = 8;
  EXPECT_FALSE(EstimateOnGrid(std::span<const Reading>{}, s).ok);
}

// A 100 000-ring-scale job passes the default threshold on its own; a 2 000-measurement
// campus AP at 0.5 m (≈ 200 000 cells: 4·10⁸ / 32 ≈ 1.2·10⁷) does not.
TEST(GridThreads, DefaultThresholdSeparatesSmallFromLargeAps) {
  const std::size_t threshold = GridEstimatorSettings{}.min_parallel_evaluations;
  EXPECT_LT(200'000.0 * 2'000 / 32, static_cast<double>(threshold));
  EXPECT_GT(200'000.0 * 100'000 / 32, static_cast<double>(threshold));
  // And the dense path of the test scene above (28 800 cells × 3 000 rings) uses threads
  // with the default threshold.
  const auto meas = BoxMeasurements(kScenes[0], 0, 60, 0, 50, 3000, 50);
  GridEstimatorSettings s = Settings(GridSearch::kDenseFast, Fusion::kSum, 2);
  s.min_parallel_evaluations = threshold;
  EXPECT_EQ(EstimateOnGrid(meas, s).threads_used, 2);
  s.search = GridSearch::kCoarseToFine;
  EXPECT_EQ(EstimateOnGrid(meas, s).threads_used, 1);
}

TEST(GridThreads, ThreadsValidated) {
  GridEstimatorSettings s;
  s.threads = 0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.threads = -3;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.threads = 1;
  EXPECT_NO_THROW(s.Validate());
}

}  // namespace
}  // namespace apmap::locate
