#include "apmap/core/resampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "apmap/core/units.h"

namespace apmap {
namespace {

// Event-based sample times: nominal period with ±jitter (uniform), seeded.
std::vector<double> JitteredTimes(double t0_s, double period_s, double jitter_s, int n,
                                  unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-jitter_s, jitter_s);
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(t0_s + i * period_s + jitter(rng));
  return t;
}

struct Collected {
  std::vector<GridSample<double>> samples;
};

Collected PushAll(UniformResampler& r, const std::vector<double>& t, const std::vector<double>& v) {
  Collected c;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const int n = r.Push(t[i], v[i]);
    EXPECT_LE(n, r.max_output_per_push());
    for (int k = 0; k < n; ++k) c.samples.push_back(r.Output(k));
  }
  return c;
}

TEST(UniformResampler, ReproducesLinearSignalExactly) {
  // Jitter ±4 ms on a 10 ms period keeps the times increasing.
  const std::vector<double> t = JitteredTimes(3.0, 0.01, 0.004, 2000, 1);
  std::vector<double> v;
  for (double ti : t) v.push_back(3.0 * ti - 2.0);
  UniformResampler r({.rate_hz = 20.0, .max_gap_s = 0.5});
  const Collected c = PushAll(r, t, v);
  ASSERT_GT(c.samples.size(), 390u);
  for (std::size_t k = 0; k < c.samples.size(); ++k) {
    const GridSample<double>& s = c.samples[k];
    EXPECT_EQ(s.index, static_cast<std::int64_t>(k));
    EXPECT_NEAR(s.t_s, t[0] + static_cast<double>(k) / 20.0, 1e-12);
    EXPECT_NEAR(s.value, 3.0 * s.t_s - 2.0, 1e-12);
    EXPECT_EQ(s.segment_start, k == 0);
    EXPECT_LE(s.t_s, t.back());
  }
  // Every grid time up to the last input is emitted.
  EXPECT_GT(c.samples.back().t_s, t.back() - 0.05);
  EXPECT_EQ(r.dropped_count(), 0);
  EXPECT_EQ(r.gap_count(), 0);
}

TEST(UniformResampler, JitteredSineAt100HzMatchesAnalyticValues) {
  // A 1.5 Hz sine sampled at 100 Hz ± 3 ms. Linear interpolation error is bounded by
  // |v''|max · Δt² / 8 with Δt the longest input interval (16 ms): (2π·1.5)² · 0.016² / 8.
  const double f_hz = 1.5;
  const std::vector<double> t = JitteredTimes(0.0, 0.01, 0.003, 3000, 7);
  std::vector<double> v;
  for (double ti : t) v.push_back(std::sin(2.0 * kPi * f_hz * ti));
  UniformResampler r({.rate_hz = 20.0, .max_gap_s = 0.5});
  const Collected c = PushAll(r, t, v);
  const double bound = std::pow(2.0 * kPi * f_hz, 2) * 0.016 * 0.016 / 8.0;
  double worst = 0.0;
  for (const auto& s : c.samples) {
    worst = std::max(worst, std::abs(s.value - std::sin(2.0 * kPi * f_hz * s.t_s)));
  }
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 1e-6);             // it is an interpolation, not a copy of the analytic function
  EXPECT_EQ(c.samples.size(), 600u);  // grid 0 .. 29.95 s
}

TEST(UniformResampler, GapLongerThanMaxRestartsTheGrid) {
  UniformResampler r({.rate_hz = 10.0, .max_gap_s = 0.5});
  std::vector<double> t, v;
  for (int i = 0; i <= 20; ++i) t.push_back(0.05 * i);         // 0 .. 1.0 s
  for (int i = 0; i <= 20; ++i) t.push_back(2.03 + 0.05 * i);  // gap of 1.03 s
  for (double ti : t) v.push_back(ti);
  const Collected c = PushAll(r, t, v);
  EXPECT_EQ(r.gap_count(), 1);
  int starts = 0;
  for (const auto& s : c.samples) {
    EXPECT_FALSE(s.t_s > 1.0 + 1e-9 && s.t_s < 2.03 - 1e-9) << "interpolated across the gap";
    EXPECT_NEAR(s.value, s.t_s, 1e-12);
    if (s.segment_start) {
      ++starts;
      EXPECT_TRUE(s.t_s == 0.0 || s.t_s == 2.03) << s.t_s;
    }
  }
  EXPECT_EQ(starts, 2);
  // Grid of the second segment is anchored at its first sample: 2.03, 2.13, ...
  ASSERT_EQ(c.samples.size(), 11u + 11u);
  EXPECT_NEAR(c.samples[12].t_s, 2.13, 1e-12);
  EXPECT_EQ(c.samples[12].index, 12);  // index keeps counting across segments
}

TEST(UniformResampler, GapUpToMaxIsInterpolated) {
  UniformResampler r({.rate_hz = 20.0, .max_gap_s = 0.5});
  EXPECT_EQ(r.Push(0.0, 0.0), 1);
  const int n = r.Push(0.5, 1.0);  // exactly max_gap: bridged, 10 grid samples 0.05 .. 0.5
  EXPECT_EQ(n, 10);
  EXPECT_LE(n, r.max_output_per_push());
  EXPECT_NEAR(r.Output(3).t_s, 0.2, 1e-12);
  EXPECT_NEAR(r.Output(3).value, 0.4, 1e-12);
  EXPECT_FALSE(r.Output(0).segment_start);
  EXPECT_EQ(r.gap_count(), 0);
}

TEST(UniformResampler, DuplicatesAndLateSamplesAreDroppedAndCounted) {
  const std::vector<double> t = JitteredTimes(0.0, 0.01, 0.002, 500, 3);
  std::vector<double> v;
  for (double ti : t) v.push_back(std::cos(ti));
  UniformResampler clean;
  const Collected reference = PushAll(clean, t, v);

  // Same stream with a duplicate after every 10th sample (same time, other value), a sample
  // older than the last one after every 17th, and a NaN value after every 23rd.
  std::vector<double> t2, v2;
  for (std::size_t i = 0; i < t.size(); ++i) {
    t2.push_back(t[i]);
    v2.push_back(v[i]);
    if (i % 10 == 0) {
      t2.push_back(t[i]);
      v2.push_back(v[i] + 100.0);
    }
    if (i % 17 == 0 && i > 0) {
      t2.push_back(t[i] - 0.007);
      v2.push_back(-100.0);
    }
    if (i % 23 == 0) {
      t2.push_back(t[i] + 0.0001);
      v2.push_back(std::numeric_limits<double>::quiet_NaN());
    }
  }
  UniformResampler dirty;
  const Collected got = PushAll(dirty, t2, v2);
  ASSERT_EQ(got.samples.size(), reference.samples.size());
  for (std::size_t k = 0; k < got.samples.size(); ++k) {
    EXPECT_DOUBLE_EQ(got.samples[k].t_s, reference.samples[k].t_s);
    EXPECT_DOUBLE_EQ(got.samples[k].value, reference.samples[k].value);
  }
  const std::int64_t expected_drops = 50 + 29 + 22;  // i%10, i%17 (i>0), i%23 for i < 500
  EXPECT_EQ(dirty.dropped_count(), expected_drops);
  EXPECT_EQ(dirty.Push(std::numeric_limits<double>::infinity(), 1.0), 0);
  EXPECT_EQ(dirty.dropped_count(), expected_drops + 1);
}

TEST(UniformResampler, ResamplesVectorsComponentwise) {
  UniformResampler3d r({.rate_hz = 4.0, .max_gap_s = 1.0});
  EXPECT_EQ(r.Push(0.0, Eigen::Vector3d(0.0, 1.0, 2.0)), 1);
  EXPECT_EQ(r.Push(0.5, Eigen::Vector3d(1.0, 1.0, 0.0)), 2);
  EXPECT_NEAR(r.Output(0).t_s, 0.25, 1e-15);
  EXPECT_TRUE(r.Output(0).value.isApprox(Eigen::Vector3d(0.5, 1.0, 1.0)));
  EXPECT_TRUE(r.Output(1).value.isApprox(Eigen::Vector3d(1.0, 1.0, 0.0)));
  EXPECT_EQ(r.Push(0.6, Eigen::Vector3d(1.0, std::nan(""), 0.0)), 0);
  EXPECT_EQ(r.dropped_count(), 1);
}

TEST(UniformResampler, ResetStartsOver) {
  UniformResampler r;
  r.Push(5.0, 1.0);
  r.Push(4.0, 1.0);
  r.Reset();
  EXPECT_EQ(r.dropped_count(), 0);
  EXPECT_EQ(r.Push(1.0, 2.0), 1);
  EXPECT_EQ(r.Output(0).index, 0);
  EXPECT_TRUE(r.Output(0).segment_start);
}

TEST(UniformResampler, RejectsBadSettings) {
  EXPECT_THROW(UniformResampler({.rate_hz = 0.0, .max_gap_s = 0.5}), std::invalid_argument);
  EXPECT_THROW(UniformResampler({.rate_hz = -20.0, .max_gap_s = 0.5}), std::invalid_argument);
  EXPECT_THROW(UniformResampler({.rate_hz = std::nan(""), .max_gap_s = 0.5}),
               std::invalid_argument);
  EXPECT_THROW(UniformResampler({.rate_hz = 20.0, .max_gap_s = 0.0}), std::invalid_argument);
  EXPECT_THROW(UniformResampler({.rate_hz = 20.0, .max_gap_s = 0.01}), std::invalid_argument);
  EXPECT_NO_THROW(UniformResampler({.rate_hz = 20.0, .max_gap_s = 0.05}));
}

}  // namespace
}  // namespace apmap
