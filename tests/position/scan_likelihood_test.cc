// The scan likelihood with the scan's common offset marginalised (scan_likelihood.h): known
// answers. ρ = 0 is the independent sum exactly; in the Gaussian limit (ε → 0) the Laplace form
// is the exact marginal, the multivariate normal with covariance diag(σ_i²) + σ_b² 11ᵀ (matrix
// determinant lemma and Sherman–Morrison, evaluated here directly).
#include "apmap/position/scan_likelihood.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace apmap::position {
namespace {

std::vector<RingTerm> Terms(const LikelihoodSettings& s) {
  std::vector<RingTerm> out;
  const double xs[] = {0.0, 20.0, 5.0, 30.0, 12.0};
  const double ys[] = {0.0, 3.0, 25.0, 18.0, -9.0};
  const double rssi[] = {-61.0, -70.0, -77.0, -80.0, -66.0};
  for (int k = 0; k < 5; ++k) {
    ResolvedAp a;
    a.x_m = xs[k];
    a.y_m = ys[k];
    a.c_dbm = -38.0;
    a.n = 2.5 + 0.2 * k;
    a.sigma_pos_m = 1.0 + k;
    a.fitted = true;
    RingTerm t = MakeRingTerm(a, 0, s, 0.0);
    t.rssi_dbm = rssi[k];
    out.push_back(t);
  }
  return out;
}

TEST(ScanLogLikelihood, IndependentWhenNothingIsShared) {
  LikelihoodSettings s;
  s.shadowing_correlation = 0.0;
  const std::vector<RingTerm> heard = Terms(s);
  std::vector<RingTerm> unheard = Terms(s);
  for (RingTerm& t : unheard) t.x_m += 40.0;
  const ScanLikelihoodModel model(s);
  std::vector<double> scratch(3 * heard.size());
  for (double x : {-5.0, 8.0, 14.0}) {
    double expected = 0.0;
    for (const RingTerm& t : heard) {
      expected += HeardLogLikelihood(t, x, 4.0, model.log_inlier, model.log_outlier);
    }
    for (const RingTerm& t : unheard) {
      expected += MissLogLikelihood(t, x, 4.0, s.detection_threshold_dbm, s.miss_probability);
    }
    EXPECT_EQ(ScanLogLikelihood(heard, unheard, x, 4.0, model, scratch.data()), expected);
  }
}

TEST(ScanLogLikelihood, GaussianLimitIsTheExactMarginal) {
  LikelihoodSettings s;
  s.outlier_fraction = 1e-30;  // every reading an inlier: a Gaussian model
  const std::vector<RingTerm> heard = Terms(s);
  const ScanLikelihoodModel model(s);
  const double sb2 = s.shadowing_correlation * s.sigma_rssi_db * s.sigma_rssi_db;
  std::vector<double> scratch(3 * heard.size());
  for (double x : {-5.0, 8.0, 14.0, 40.0}) {
    const double y = 6.0;
    const int n = static_cast<int>(heard.size());
    Eigen::VectorXd r(n);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(n, n, sb2);
    for (int i = 0; i < n; ++i) {
      double mu = 0.0, var = 0.0;
      RingMeanAndVariance(heard[static_cast<std::size_t>(i)], x, y, mu, var);
      r(i) = heard[static_cast<std::size_t>(i)].rssi_dbm - mu;
      cov(i, i) += var;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(cov);
    const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    const double exact =
        -0.5 * (r.dot(llt.solve(r)) + log_det + n * 1.8378770664093453) + n * model.log_inlier;
    EXPECT_NEAR(ScanLogLikelihood(heard, {}, x, y, model, scratch.data()), exact, 1e-9) << x;
  }
}

}  // namespace
}  // namespace apmap::position
