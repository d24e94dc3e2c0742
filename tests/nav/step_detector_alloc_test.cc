// The per-sample code allocates nothing: global operator new is replaced in this test binary
// and counts calls while a window is open (StepDetector::Update, UniformResampler::Push,
// ButterworthLowPass::Update over a walk with gaps, duplicates and the walking gate opening).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "apmap/core/butterworth.h"
#include "apmap/core/resampler.h"
#include "apmap/nav/step_detector.h"
#include "step_signal.h"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// noinline: inlined into gtest's `new`/`delete` pairs, GCC 12 would see malloc/free meet a
// builtin operator new and warn (-Wmismatched-new-delete, a false positive at -O2).
[[gnu::noinline]] void* operator new(std::size_t size) {
  if (counting.load()) ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
  allocations = 0;
  counting = true;
  for (const Vec3Sample& s : walk) {
    steps += detector.Update(s.t_s, s.value);
    const int n = resampler.Push(s.t_s, s.value.z());
    for (int k = 0; k < n; ++k) sink += filter.Update(resampler.Output(k).value);
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(steps, 150);
  EXPECT_EQ(detector.gap_count(), 1);
  EXPECT_EQ(detector.dropped_sample_count(), 2);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace apmap::nav
