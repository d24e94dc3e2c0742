// The per-sample code allocates nothing (tests/alloc_counter.h counts global operator new calls
// while a window is open): StepDetector::Update, UniformResampler::Push and
// ButterworthLowPass::Update over a walk with gaps, duplicates and the walking gate opening.
#include <gtest/gtest.h>

#include <vector>

#include "alloc_counter.h"
#include "apmap/core/butterworth.h"
#include "apmap/core/resampler.h"
#include "apmap/nav/step_detector.h"
#include "step_signal.h"

namespace apmap::nav {
namespace {

TEST(StepDetectorAllocation, UpdateAllocatesNothing) {
  apmap::testing::WalkSpec spec;
  spec.steps = 200;
  std::vector<Vec3Sample> walk = apmap::testing::SimulateWalk(spec);
  // A duplicate, a late sample and a 2 s gap in the middle.
  walk.insert(walk.begin() + 3000, walk[3000]);
  walk.insert(walk.begin() + 4000, walk[3990]);
  for (std::size_t i = 6000; i < walk.size(); ++i) walk[i].t_s += 2.0;

  StepDetector detector;
  UniformResampler resampler;
  ButterworthLowPass filter;
  std::int64_t steps = 0;
  double sink = 0.0;
  apmap::testing::StartCountingAllocations();
  for (const Vec3Sample& s : walk) {
    steps += detector.Update(s.t_s, s.value);
    const int n = resampler.Push(s.t_s, s.value.z());
    for (int k = 0; k < n; ++k) sink += filter.Update(resampler.Output(k).value);
  }
  EXPECT_EQ(apmap::testing::StopCountingAllocations(), 0);
  EXPECT_GT(steps, 150);
  EXPECT_EQ(detector.gap_count(), 1);
  EXPECT_EQ(detector.dropped_sample_count(), 2);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace apmap::nav
