#include "apmap/core/least_squares.h"

#include <gtest/gtest.h>

#include <random>

namespace apmap {
namespace {

TEST(LeastSquares, RecoversThesisErrorModelFromNoiselessPoints) {
  // e = -0.2398 + 0.0152 t + 0.1081 d (thesis eq. 8.4.1) sampled at 140 points.
  Eigen::MatrixXd x(140, 3);
  Eigen::VectorXd y(140);
  for (int i = 0; i < 140; ++i) {
    const double t = i * 1.0;
    const double d = 30.0 * std::abs(std::sin(i * 0.1));
    x.row(i) << 1.0, t, d;
    y(i) = -0.2398 + 0.0152 * t + 0.1081 * d;
  }
  const auto s = SolveLeastSquares(x, y);
  ASSERT_TRUE(s.usable);
  EXPECT_NEAR(s.coefficients(0), -0.2398, 1e-10);
  EXPECT_NEAR(s.coefficients(1), 0.0152, 1e-12);
  EXPECT_NEAR(s.coefficients(2), 0.1081, 1e-12);
  EXPECT_NEAR(s.residual_std, 0.0, 1e-10);
}

TEST(LeastSquares, ResidualStdMatchesNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  const int n = 20000;
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    x.row(i) << 1.0, i * 0.001;
    y(i) = 2.0 - 3.0 * i * 0.001 + noise(rng);
  }
  const auto s = SolveLeastSquares(x, y);
  ASSERT_TRUE(s.usable);
  EXPECT_NEAR(s.residual_std, 0.5, 0.01);
  EXPECT_NEAR(s.coefficients(1), -3.0, 0.03);
}

TEST(LeastSquares, RankDeficientIsNotUsable) {
  Eigen::MatrixXd x(4, 2);
  x << 1, 2, 1, 2, 1, 2, 1, 2;
  Eigen::VectorXd y(4);
  y << 1, 2, 3, 4;
  EXPECT_FALSE(SolveLeastSquares(x, y).usable);
  EXPECT_FALSE(SolveLeastSquares(Eigen::MatrixXd(0, 3), Eigen::VectorXd(0)).usable);
}

}  // namespace
}  // namespace apmap
