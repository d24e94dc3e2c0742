#include "apmap/core/butterworth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "apmap/core/units.h"

namespace apmap {
namespace {

// Reference implementation of b(z)/a(z) in direct form I, for the cascade comparison.
std::vector<double> DirectFormFilter(const TransferFunction& tf, const std::vector<double>& x) {
  std::vector<double> y(x.size(), 0.0);
  for (std::size_t n = 0; n < x.size(); ++n) {
    double acc = 0.0;
    for (std::size_t k = 0; k < tf.b.size() && k <= n; ++k) acc += tf.b[k] * x[n - k];
    for (std::size_t k = 1; k < tf.a.size() && k <= n; ++k) acc -= tf.a[k] * y[n - k];
    y[n] = acc;
  }
  return y;
}

ButterworthSettings Settings(int order, double cutoff_hz, double rate_hz,
                             FilterInitialState init = FilterInitialState::kZero) {
  ButterworthSettings s;
  s.order = order;
  s.cutoff_hz = cutoff_hz;
  s.rate_hz = rate_hz;
  s.initial_state = init;
  return s;
}

TEST(ButterworthLowPass, GoldenOrder4Cutoff2HzRate20Hz) {
  // Reference coefficients: the thesis' filter (§6.2) as designed by MATLAB butter(4, 2/10)
  // and scipy.signal.butter(4, 2, fs=20), both bilinear with prewarping.
  const ButterworthLowPass filter(Settings(4, 2.0, 20.0));
  const TransferFunction tf = filter.DirectForm();
  const std::vector<double> b = {0.0048243434, 0.0192973734, 0.0289460601, 0.0192973734,
                                 0.0048243434};
  const std::vector<double> a = {1.0, -2.3695130072, 2.3139884144, -1.0546654059, 0.1873794924};
  ASSERT_EQ(tf.b.size(), b.size());
  ASSERT_EQ(tf.a.size(), a.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    EXPECT_NEAR(tf.b[k], b[k], 1e-9) << "b[" << k << "]";
    EXPECT_NEAR(tf.a[k], a[k], 1e-9) << "a[" << k << "]";
  }
  EXPECT_EQ(filter.section_count(), 2);
  EXPECT_NEAR(filter.MagnitudeDb(2.0), -3.0103, 0.01);
  EXPECT_NEAR(filter.MagnitudeDb(4.0), -27.97, 0.01);
  // Analytic: |H|² = 1 / (1 + (tan(πf/fs) / tan(πfc/fs))^(2N)); at 4 Hz the ratio is √5 exactly.
  EXPECT_NEAR(filter.Magnitude(4.0), 1.0 / std::sqrt(626.0), 1e-12);
}

TEST(ButterworthLowPass, CascadeImpulseResponseEqualsDirectForm) {
  for (int order : {1, 2, 3, 4, 5, 6, 7, 8}) {
    ButterworthLowPass filter(Settings(order, 3.0, 50.0));
    std::vector<double> impulse(300, 0.0);
    impulse[0] = 1.0;
    const std::vector<double> expected = DirectFormFilter(filter.DirectForm(), impulse);
    // The direct form itself loses digits as the order grows (its poles cluster near z = 1):
    // at order 8 it differs from the cascade by ~1.5e-12, hence the looser bound there.
    const double tolerance = order <= 4 ? 1e-13 : 1e-10;
    for (std::size_t n = 0; n < impulse.size(); ++n) {
      EXPECT_NEAR(filter.Update(impulse[n]), expected[n], tolerance)
          << "order " << order << " n " << n;
    }
  }
}

TEST(ButterworthLowPass, DcGainIsOne) {
  for (int order = 1; order <= ButterworthLowPass::kMaxOrder; ++order) {
    ButterworthLowPass filter(Settings(order, 2.0, 20.0));
    EXPECT_NEAR(filter.Magnitude(0.0), 1.0, 1e-12) << order;
    const TransferFunction tf = filter.DirectForm();
    double sum_b = 0.0, sum_a = 0.0;
    for (double v : tf.b) sum_b += v;
    for (double v : tf.a) sum_a += v;
    EXPECT_NEAR(sum_b / sum_a, 1.0, 1e-9) << order;
    double y = 0.0;
    for (int n = 0; n < 2000; ++n) y = filter.Update(1.0);  // step response settles at 1
    EXPECT_NEAR(y, 1.0, 1e-9) << order;
  }
}

TEST(ButterworthLowPass, MinusThreeDecibelsAtCutoffForEveryOrder) {
  for (int order : {1, 2, 3, 4, 6, 8}) {
    for (double cutoff_hz : {0.5, 2.0, 9.0}) {
      const ButterworthLowPass filter(Settings(order, cutoff_hz, 20.0));
      EXPECT_NEAR(filter.MagnitudeDb(cutoff_hz), -3.0103, 1e-4)
          << "order " << order << " cutoff " << cutoff_hz;
    }
  }
}

TEST(ButterworthLowPass, MagnitudeIsMonotoneAndMatchesAnalyticForm) {
  // Prewarped bilinear Butterworth: |H(f)|² = 1 / (1 + (tan(πf/fs) / tan(πfc/fs))^(2N)),
  // maximally flat and monotone from 1 at DC to 0 at Nyquist.
  for (int order : {1, 3, 6}) {
    const ButterworthLowPass filter(Settings(order, 2.0, 20.0));
    double previous = 1.0;
    for (double f = 0.0; f < 10.0; f += 0.05) {
      const double m = filter.Magnitude(f);
      EXPECT_LE(m, previous + 1e-14) << "order " << order << " f " << f;
      const double ratio = std::tan(kPi * f / 20.0) / std::tan(kPi * 2.0 / 20.0);
      EXPECT_NEAR(m, 1.0 / std::sqrt(1.0 + std::pow(ratio, 2.0 * order)), 1e-12);
      previous = m;
    }
  }
}

TEST(ButterworthLowPass, SteadyStateInitialisationRemovesTheStartTransient) {
  ButterworthLowPass steady(Settings(4, 2.0, 20.0, FilterInitialState::kSteadyStateFirstSample));
  ButterworthLowPass zero(Settings(4, 2.0, 20.0, FilterInitialState::kZero));
  double worst_steady = 0.0, first_zero = 0.0;
  for (int n = 0; n < 200; ++n) {
    worst_steady = std::max(worst_steady, std::abs(steady.Update(9.81) - 9.81));
    const double z = zero.Update(9.81);
    if (n == 0) first_zero = z;
  }
  EXPECT_LT(worst_steady, 1e-12);
  EXPECT_LT(first_zero, 0.1);  // the zero-state filter starts near 0: a 9.8 m/s² transient

  // Steady state also holds after an explicit re-initialisation mid-stream.
  for (int n = 0; n < 50; ++n) steady.Update(std::sin(n));
  steady.ResetSteadyState(-3.0);
  for (int n = 0; n < 50; ++n) EXPECT_NEAR(steady.Update(-3.0), -3.0, 1e-12);

  // Reset returns to "initialise on the next sample".
  steady.Reset();
  EXPECT_NEAR(steady.Update(42.0), 42.0, 1e-12);
}

TEST(ButterworthLowPass, AttenuatesAboveCutoffInTheTimeDomain) {
  // A 5 Hz sine through the 2 Hz / 20 Hz filter: amplitude after settling equals |H(5 Hz)|.
  ButterworthLowPass filter(Settings(4, 2.0, 20.0));
  const double expected = filter.Magnitude(5.0);
  double peak = 0.0;
  for (int n = 0; n < 400; ++n) {
    const double y = filter.Update(std::sin(2.0 * kPi * 5.0 * (n + 0.25) / 20.0));
    if (n > 200) peak = std::max(peak, std::abs(y));
  }
  // Sampled at 4 points per period at phases 0.25 + k/4 cycles: the peak is sampled exactly
  // up to the filter's phase shift, so compare with a 10 % window.
  EXPECT_LE(peak, expected * 1.0001);
  EXPECT_GT(peak, expected * 0.7);
}

TEST(ButterworthLowPass, RejectsNonFiniteInput) {
  ButterworthLowPass filter(Settings(2, 2.0, 20.0, FilterInitialState::kSteadyStateFirstSample));
  EXPECT_NEAR(filter.Update(1.0), 1.0, 1e-15);
  EXPECT_NEAR(filter.Update(std::numeric_limits<double>::quiet_NaN()), 1.0, 1e-15);
  EXPECT_EQ(filter.rejected_count(), 1);
  EXPECT_NEAR(filter.Update(1.0), 1.0, 1e-12);
}

TEST(ButterworthLowPass, RejectsBadSettings) {
  EXPECT_THROW(ButterworthLowPass(Settings(0, 2.0, 20.0)), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(Settings(9, 2.0, 20.0)), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(Settings(4, 10.0, 20.0)), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(Settings(4, 0.0, 20.0)), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(Settings(4, -1.0, 20.0)), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(Settings(4, 2.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(Settings(4, std::nan(""), 20.0)), std::invalid_argument);
  EXPECT_NO_THROW(ButterworthLowPass(Settings(8, 9.99, 20.0)));
}

}  // namespace
}  // namespace apmap
