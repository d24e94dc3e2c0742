#include "apmap/locate/path_loss_pairs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "apmap/locate/grid_normalisation.h"

namespace apmap::locate {
namespace {

Measurement At(const char* bssid, double x_m, double y_m, double rssi_dbm) {
  Measurement m;
  m.bssid = bssid;
  m.x_m = x_m;
  m.y_m = y_m;
  m.rssi_dbm = rssi_dbm;
  return m;
}

// AP a at (0, 0), b at (10, 0): a 3-4-5 triangle gives d = 5; unknown APs, RSSI ≥ 0 dBm,
// non-finite positions and d = 0 are left out.
TEST(PairWithKnownAps, DistancesToTheKnownPositions) {
  const std::vector<Measurement> meas = {
      At("a", 3, 4, -50),  At("b", 10, 2, -60),
      At("c", 1, 1, -40),  At("a", 0, 0, -20),
      At("a", 6, 8, 0.0),  At("a", std::numeric_limits<double>::quiet_NaN(), 0, -70),
      At("a", 0, -1, -45),
  };
  const KnownApPairs p = PairWithKnownAps(meas, {{"a", 0, 0}, {"b", 10, 0}});
  ASSERT_EQ(p.per_ap.size(), 2u);
  EXPECT_EQ(p.per_ap.at("a").distance_m, (std::vector<double>{5.0, 1.0}));
  EXPECT_EQ(p.per_ap.at("a").rssi_dbm, (std::vector<double>{-50.0, -45.0}));
  EXPECT_EQ(p.per_ap.at("b").distance_m, (std::vector<double>{2.0}));
  EXPECT_EQ(p.pooled.distance_m, (std::vector<double>{5.0, 2.0, 1.0}));
  EXPECT_EQ(p.pooled.rssi_dbm, (std::vector<double>{-50.0, -60.0, -45.0}));
}

TEST(PairWithKnownAps, LastListedPositionWins) {
  const KnownApPairs p = PairWithKnownAps({At("a", 3, 4, -50)}, {{"a", 100, 100}, {"a", 0, 0}});
  EXPECT_EQ(p.pooled.distance_m, (std::vector<double>{5.0}));
}

TEST(NormaliseToPeak, ProbabilityDomain) {
  Grid g;
  g.spec.nx = 3;
  g.spec.ny = 1;
  g.values = {1.0, 4.0, 2.0};
  EXPECT_EQ(NormaliseToPeak(g, GridDomain::kProbability), (std::vector<double>{0.25, 1.0, 0.5}));
  g.values = {0.0, 0.0, 0.0};  // no mass: all 0, not NaN
  EXPECT_EQ(NormaliseToPeak(g, GridDomain::kProbability), (std::vector<double>{0.0, 0.0, 0.0}));
}

// exp(L − max L): a log-likelihood 1 below the peak is e^−1 of it.
TEST(NormaliseToPeak, LogLikelihoodDomain) {
  Grid g;
  g.values = {-1001.0, -1000.0, -1000.0 - std::log(2.0)};
  const std::vector<double> v = NormaliseToPeak(g, GridDomain::kLogLikelihood);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], std::exp(-1.0));
  EXPECT_DOUBLE_EQ(v[1], 1.0);
  EXPECT_NEAR(v[2], 0.5, 1e-12);  // log(2) rounded at magnitude 1000
  EXPECT_TRUE(NormaliseToPeak(Grid{}, GridDomain::kLogLikelihood).empty());
}

}  // namespace
}  // namespace apmap::locate
