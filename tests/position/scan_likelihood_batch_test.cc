// The batch likelihood (scan_likelihood_batch.h) against ScanLogLikelihood, the reference it
// replaces in LocateScan: random scenes (seeded) of 120 heard and 64 unheard terms, with and
// without the scan offset, readings that are outliers, positions far outside the APs; the
// log P(miss) table against std::erfc; a position's value independent of its block.
#include "apmap/position/scan_likelihood_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace apmap::position {
namespace {

struct Scene {
  std::vector<RingTerm> heard, unheard;
};

Scene RandomScene(const LikelihoodSettings& s, std::mt19937& rng, std::size_t heard,
                  std::size_t unheard) {
  std::uniform_real_distribution<double> place(-60.0, 60.0), c(-50.0, -30.0), n(1.8, 4.0),
      sigma(0.3, 12.0), rssi(-95.0, -35.0), age(0.0, 3.0);
  std::uniform_int_distribution<int> floors(0, 2), heard_of_site(1, 3);
  Scene scene;
  for (std::size_t k = 0; k < heard + unheard; ++k) {
    ResolvedAp a;
    a.x_m = place(rng);
    a.y_m = place(rng);
    a.c_dbm = c(rng);
    a.n = n(rng);
    a.sigma_pos_m = sigma(rng);
    a.fitted = k % 3 != 0;
    RingTerm t = MakeRingTerm(a, floors(rng), s, k < heard ? age(rng) : 0.0);
    if (k < heard) {
      t.rssi_dbm = rssi(rng);  // uniform: many far off their ring (the outlier branch)
      t.weight = 1.0 / heard_of_site(rng);
      scene.heard.push_back(t);
    } else {
      scene.unheard.push_back(t);
    }
  }
  return scene;
}

void ExpectMatchesReference(const LikelihoodSettings& s, unsigned seed, double extent_m) {
  std::mt19937 rng(seed);
  const Scene scene = RandomScene(s, rng, 120, 64);
  const ScanLikelihoodModel model(s);
  ScanLikelihoodBatch batch(model);
  batch.SetTerms(scene.heard, scene.unheard);
  std::uniform_real_distribution<double> place(-extent_m, extent_m);
  std::vector<double> x(37), y(37), ll(37);  // not a multiple of the block
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = place(rng), y[k] = place(rng);
  batch.Evaluate(x, y, ll);
  std::vector<double> scratch(3 * scene.heard.size());
  double max_error = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double expected =
        ScanLogLikelihood(scene.heard, scene.unheard, x[k], y[k], model, scratch.data());
    ASSERT_TRUE(std::isfinite(expected));
    // Sums of ~180 terms, |ll| ≈ 100–500: seen ≤ 6e-13 (≈ 1e-15 relative); 1e-11 leaves 16×.
    EXPECT_NEAR(ll[k], expected, 1e-11) << k;
    max_error = std::max(max_error, std::abs(ll[k] - expected));
  }
  ::testing::Test::RecordProperty("max_abs_error", std::to_string(max_error));
}

TEST(ScanLikelihoodBatch, MatchesScanLogLikelihood) {
  for (unsigned seed : {1u, 2u, 3u}) ExpectMatchesReference({}, seed, 80.0);
}

TEST(ScanLikelihoodBatch, MatchesWithoutTheScanOffset) {
  LikelihoodSettings s;
  s.shadowing_correlation = 0.0;
  for (unsigned seed : {4u, 5u}) ExpectMatchesReference(s, seed, 80.0);
}

TEST(ScanLikelihoodBatch, MatchesFarFromTheAps) {
  // 5 km away: μ far below every reading (outliers) and every unheard site inaudible.
  ExpectMatchesReference({}, 6, 5000.0);
}

TEST(ScanLikelihoodBatch, MatchesForOtherModelConstants) {
  LikelihoodSettings s;
  s.outlier_fraction = 0.01;
  s.miss_probability = 0.01;
  s.sigma_rssi_db = 4.0;
  s.shadowing_correlation = 0.8;
  ExpectMatchesReference(s, 7, 80.0);
}

TEST(ScanLikelihoodBatch, MissTableAgreesWithErfc) {
  // The header's errors (1.4e-15, 8e-15, 2.6e-13) with a little room for the rounding of
  // std::erfc and std::log in the exact values.
  const std::pair<double, double> cases[] = {{0.2, 3e-15}, {0.01, 1.5e-14}, {1e-6, 4e-13}};
  for (const auto& [q, bound] : cases) {
    LikelihoodSettings s;
    s.miss_probability = q;
    const ScanLikelihoodBatch batch{ScanLikelihoodModel(s)};
    for (int i = 0; i <= 240000; ++i) {
      const double u = -7.0 + 14.0 * i / 240000.0;
      const double exact = u > 6.0 ? std::log(q) : std::log(q + (1.0 - q) * 0.5 * std::erfc(u));
      ASSERT_NEAR(batch.MissLog(u), exact, bound) << "q " << q << " u " << u;
    }
  }
}

TEST(ScanLikelihoodBatch, ValueDoesNotDependOnTheBlock) {
  std::mt19937 rng(8);
  const LikelihoodSettings s;
  const Scene scene = RandomScene(s, rng, 40, 20);
  ScanLikelihoodBatch batch{ScanLikelihoodModel(s)};
  batch.SetTerms(scene.heard, scene.unheard);
  std::uniform_real_distribution<double> place(-60.0, 60.0);
  std::vector<double> x(40), y(40), ll(40);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = place(rng), y[k] = place(rng);
  batch.Evaluate(x, y, ll);
  for (std::size_t k = 0; k < x.size(); ++k) {
    double one = 0.0;
    batch.Evaluate({&x[k], 1}, {&y[k], 1}, {&one, 1});
    EXPECT_EQ(one, ll[k]) << k;
  }
}

TEST(ScanLikelihoodBatch, NoTermsGiveZero) {
  ScanLikelihoodBatch batch{ScanLikelihoodModel(LikelihoodSettings{})};
  batch.SetTerms({}, {});
  std::vector<double> x{1.0, 2.0}, y{3.0, 4.0}, ll(2, 1.0);
  batch.Evaluate(x, y, ll);
  EXPECT_EQ(ll[0], 0.0);
  EXPECT_EQ(ll[1], 0.0);
}

}  // namespace
}  // namespace apmap::position
