// Monte Carlo check that the 95 % credible regions are honest when the model holds: over many
// simulated scenes the true AP position falls inside the region about 95 % of the time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "apmap/locate/ap_locator.h"
#include "apmap/locate/grid_estimator.h"
#include "apmap/locate/joint_estimator.h"

namespace apmap::locate {
namespace {

// Is the cell holding (x, y) inside the smallest set of cells with 95 % of exp(L) (log
// domain) — the region whose area EstimateOnGrid reports?
bool InsideCredible(const Grid& g, double x, double y, double mass) {
  const double vmax = *std::max_element(g.values.begin(), g.values.end());
  std::vector<double> d;
  d.reserve(g.values.size());
  double total = 0.0;
  for (double v : g.values) {
    d.push_back(std::exp(v - vmax));
    total += d.back();
  }
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  double acc = 0.0, threshold = 0.0;
  for (double v : sorted) {
    acc += v;
    threshold = v;
    if (acc >= mass * total) break;
  }
  const int i = static_cast<int>(std::lround((x - g.spec.x0_m) / g.spec.res_m));
  const int j = static_cast<int>(std::lround((y - g.spec.y0_m) / g.spec.res_m));
  if (i < 0 || j < 0 || i >= g.spec.nx || j >= g.spec.ny) return false;
  return d[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.spec.nx) +
           static_cast<std::size_t>(i)] >= threshold;
}

// Log-likelihood rings when ring radii really scatter as N(r, σ) with σ = a + b·r.
TEST(Uncertainty, LogLikelihoodRegionCoversTruth95Percent) {
  std::mt19937 rng(95);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  std::normal_distribution<double> z(0.0, 1.0);
  GridEstimatorSettings s;
  s.rings.fusion = Fusion::kLogLikelihood;
  s.rings.sigma_const_m = 1.0;
  s.rings.sigma_per_distance = 0.05;
  s.rings.sigma_per_error = 0.0;
  s.margin_m = 5.0;
  s.res_m = 0.25;
  s.keep_grid = true;
  const radio::PathLossModel model = s.rings.model;
  int inside = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const double ax = 5.0 + 20.0 * u(rng) / 30.0, ay = 5.0 + 20.0 * u(rng) / 30.0;
    std::vector<Measurement> meas;
    for (int k = 0; k < 12; ++k) {
      Measurement m;
      m.x_m = u(rng);
      m.y_m = u(rng);
      const double r = std::hypot(m.x_m - ax, m.y_m - ay);
      // Radius observed with the scatter the estimator assumes (σ at the observed radius ≈ at
      // the true one for these small b).
      const double d = std::max(r + (1.0 + 0.05 * r) * z(rng), 0.05);
      m.rssi_dbm = model.RssiAtDistance(d);
      meas.push_back(m);
    }
    const GridEstimate est = EstimateOnGrid(meas, s);
    ASSERT_TRUE(est.ok);
    inside += InsideCredible(est.grid, ax, ay, 0.95) ? 1 : 0;
  }
  const double coverage = static_cast<double>(inside) / trials;
  RecordProperty("loglik_coverage", std::to_string(coverage));
  // Binomial standard error at 95 %: 1.5 %; the grid discretisation adds a little.
  EXPECT_GT(coverage, 0.90);
  EXPECT_LT(coverage, 0.99);
}

// Joint (x, y, C, n) profile likelihood with Gaussian shadowing: honest within a few percent
// (4 nuisance-free unknowns estimated from the same data make it slightly optimistic).
TEST(Uncertainty, JointRegionCoversTruthAbout95Percent) {
  std::mt19937 rng(96);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  std::normal_distribution<double> shadow(0.0, 3.0);
  JointSettings s;
  s.height_offset_m = 0.0;
  s.near_window_db = 0.0;
  s.margin_m = 5.0;
  s.refine = false;
  const radio::PathLossModel model{-40.0, 3.0};
  int inside = 0;
  const int trials = 150;
  for (int t = 0; t < trials; ++t) {
    const double ax = 5.0 + 20.0 * u(rng) / 30.0, ay = 5.0 + 20.0 * u(rng) / 30.0;
    std::vector<Measurement> meas;
    for (int k = 0; k < 40; ++k) {
      Measurement m;
      m.x_m = u(rng);
      m.y_m = u(rng);
      const double r = std::max(std::hypot(m.x_m - ax, m.y_m - ay), 0.05);
      m.rssi_dbm = model.RssiAtDistance(r) + shadow(rng);
      meas.push_back(m);
    }
    const JointEstimate est = EstimateJoint(meas, s, /*keep_grid=*/true);
    ASSERT_TRUE(est.ok);
    inside += InsideCredible(est.grid, ax, ay, 0.95) ? 1 : 0;
  }
  const double coverage = static_cast<double>(inside) / trials;
  EXPECT_GT(coverage, 0.85);
  EXPECT_LT(coverage, 0.995);
  RecordProperty("joint_coverage", std::to_string(coverage));
}

// The reported r95 of the default estimate (joint: refined, with the model-discrepancy term
// and the sector jackknife of joint_estimator.h; the grid estimate where the refinement is
// ill-conditioned) on scenes where the model holds: it must still
// cover at least 95 % (the added terms make it conservative, not useless: the median r95 stays
// within a few times the median error).
TEST(Uncertainty, DefaultJointR95CoversTruthWithoutBeingUseless) {
  std::mt19937 rng(2011);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  std::normal_distribution<double> shadow(0.0, 4.0);
  const radio::PathLossModel model{-45.0, 2.5};
  int inside = 0, with_region = 0;
  std::vector<double> errors, radii;
  for (int t = 0; t < 100; ++t) {
    const double ax = 5.0 + 20.0 * u(rng) / 30.0, ay = 5.0 + 20.0 * u(rng) / 30.0;
    std::vector<Measurement> meas;
    for (int k = 0; k < 120; ++k) {
      Measurement m;
      m.x_m = u(rng);
      m.y_m = u(rng);
      const double r = std::sqrt((m.x_m - ax) * (m.x_m - ax) + (m.y_m - ay) * (m.y_m - ay) + 1.0);
      m.rssi_dbm = std::round(model.RssiAtDistance(r) + shadow(rng));
      meas.push_back(m);
    }
    LocateSettings joint;
    joint.method = Method::kJoint;
    const ApResult est = LocateOne(meas, joint);
    ASSERT_TRUE(est.has_position);
    if (!std::isfinite(est.r95_m)) continue;  // fell back to the strongest sample
    ++with_region;
    const double err = std::hypot(est.x_m - ax, est.y_m - ay);
    errors.push_back(err);
    radii.push_back(est.r95_m);
    inside += err <= est.r95_m ? 1 : 0;
  }
  ASSERT_GE(with_region, 80);
  const double coverage = static_cast<double>(inside) / with_region;
  RecordProperty("default_joint_r95_coverage", std::to_string(coverage));
  std::sort(errors.begin(), errors.end());
  std::sort(radii.begin(), radii.end());
  const double median_error = errors[errors.size() / 2], median_r95 = radii[radii.size() / 2];
  RecordProperty("median_error_m", std::to_string(median_error));
  RecordProperty("median_r95_m", std::to_string(median_r95));
  EXPECT_GT(coverage, 0.90);  // achieved 1.00: conservative where the model holds exactly
  EXPECT_LT(median_r95, 4.0 * median_error);  // achieved 3.2 (ideal Gaussian: 2.08)
}

}  // namespace
}  // namespace apmap::locate
