#include "apmap/position/fingerprint_knn.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "apmap/core/statistics.h"
#include "apmap/position/scan_evaluation.h"
#include "position/scene.h"

namespace apmap::position {
namespace {

// A database of noise-free scans every 3 m over the 90 × 45 m grid of APs (15 m apart).
FingerprintKnn Database(const std::vector<testing::TrueAp>& world, KnnSettings settings) {
  FingerprintKnn knn(settings);
  std::mt19937 rng(1);
  for (double y = 1.5; y < 45.0; y += 3.0) {
    for (double x = 1.5; x < 90.0; x += 3.0)
      knn.Add(testing::Simulate(world, x, y, 0, 0.0, rng), x, y);
  }
  return knn;
}

TEST(FingerprintKnn, ANoiseFreeScanAtADatabasePlaceFindsIt) {
  const auto world = testing::GridAps(6, 3, 15.0);
  const FingerprintKnn knn = Database(world, {.k = 1});
  EXPECT_EQ(knn.size(), 30u * 15u);
  std::mt19937 rng(2);
  const Fix fix = knn.Locate(testing::Simulate(world, 40.5, 22.5, 0, 0.0, rng));
  ASSERT_TRUE(fix.ok);
  EXPECT_DOUBLE_EQ(fix.x_m, 40.5);
  EXPECT_DOUBLE_EQ(fix.y_m, 22.5);
  EXPECT_TRUE(std::isnan(fix.r95_m));  // no calibrated radius
  EXPECT_EQ(fix.used, 18u);            // every AP of the world is in the database
}

// The cosine compares the profile's shape: the same levels above −100 dBm halved (a phone of
// less gain, seen on the dB-above-floor scale) still match their place, where the Euclidean
// distance would move the scan to a place where everything is weaker.
TEST(FingerprintKnn, CosineReadsTheProfilesShapeNotItsLevel) {
  const auto world = testing::GridAps(6, 3, 15.0);
  const FingerprintKnn knn = Database(world, {.k = 1});
  std::mt19937 rng(3);
  Scan scan = testing::Simulate(world, 64.5, 10.5, 0, 0.0, rng);
  for (WifiObservation& o : scan.observations) o.rssi_dbm = -100.0 + 0.5 * (o.rssi_dbm + 100.0);
  const Fix fix = knn.Locate(scan);
  EXPECT_DOUBLE_EQ(fix.x_m, 64.5);
  EXPECT_DOUBLE_EQ(fix.y_m, 10.5);
}

// Scans of the correlated-shadowing world at random places: with k = 7 the mean of the
// neighbours lands within about one grid step. (Measured: median 3.37 m, p90 6.97 m over 200
// scans.)
TEST(FingerprintKnn, AccurateOnASimulatedFloor) {
  const auto world = testing::GridAps(6, 3, 15.0);
  const FingerprintKnn knn = Database(world, {});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(5.0, 85.0), uy(5.0, 40.0);
  std::vector<double> errors;
  for (int k = 0; k < 200; ++k) {
    const double x = ux(rng), y = uy(rng);
    const Fix fix = knn.Locate(testing::SimulateCorrelated(world, x, y, 0, rng));
    ASSERT_TRUE(fix.ok);
    errors.push_back(std::hypot(fix.x_m - x, fix.y_m - y));
  }
  std::printf("kNN, simulated floor: median %.2f m, p90 %.2f m\n", Quantile(errors, 0.5),
              Quantile(errors, 0.9));
  EXPECT_LT(Quantile(errors, 0.5), 4.5);
  EXPECT_LT(Quantile(errors, 0.9), 9.0);
}

// The thesis' argument for a model-based map: fingerprints exist only where the survey went
// (here one corridor, y = 22.5 m), so kNN places a scan 15 m beside it on the corridor; the AP
// map (positions known to σ = 1 m) places it where it is. (Measured: kNN median 15.35 m,
// LocateScan 3.13 m over 60 scans.)
TEST(FingerprintKnn, CannotLeaveTheSurveyWhereTheApMapCan) {
  const auto world = testing::GridAps(6, 3, 15.0);
  FingerprintKnn knn;
  std::mt19937 rng(5);
  for (double x = 1.5; x < 90.0; x += 1.5)
    knn.Add(testing::SimulateCorrelated(world, x, 22.5, 0, rng), x, 22.5);
  const ApMap map(testing::MapOf(world, 2.448, false));
  std::vector<double> knn_m, map_m;
  for (double x = 6.0; x < 84.0; x += 1.3) {
    const Scan scan = testing::SimulateCorrelated(world, x, 7.5, 0, rng);
    const Fix a = knn.Locate(scan), b = LocateScan(map, scan);
    ASSERT_TRUE(a.ok && b.ok);
    knn_m.push_back(std::hypot(a.x_m - x, a.y_m - 7.5));
    map_m.push_back(std::hypot(b.x_m - x, b.y_m - 7.5));
  }
  std::printf("off the survey: kNN median %.2f m, AP map %.2f m\n", Quantile(knn_m, 0.5),
              Quantile(map_m, 0.5));
  EXPECT_GT(Quantile(knn_m, 0.5), 12.0);
  EXPECT_LT(Quantile(map_m, 0.5), 5.0);
}

TEST(FingerprintKnn, NothingSharedNoFixAndFewerPlacesThanK) {
  FingerprintKnn knn({.k = 7});
  knn.Add(Scan{0.0, {{"aa:00:00:00:00:01", "", -50.0, 0.0, 0.0}}}, 0.0, 0.0);
  knn.Add(Scan{0.0, {{"aa:00:00:00:00:01", "", -70.0, 0.0, 0.0}}}, 10.0, 4.0);
  knn.Add(Scan{0.0, {{"aa:00:00:00:00:02", "", -60.0, 0.0, 0.0}}}, 50.0, 50.0);
  EXPECT_FALSE(knn.Locate(Scan{0.0, {{"bb:00:00:00:00:01", "", -40.0, 0.0, 0.0}}}).ok);
  // Below the missing level is not heard.
  EXPECT_FALSE(knn.Locate(Scan{0.0, {{"aa:00:00:00:00:01", "", -101.0, 0.0, 0.0}}}).ok);
  // Two places share the BSSID: their mean, the third never counts.
  const Fix fix = knn.Locate(Scan{0.0, {{"aa:00:00:00:00:01", "", -55.0, 0.0, 0.0}}});
  ASSERT_TRUE(fix.ok);
  EXPECT_DOUBLE_EQ(fix.x_m, 5.0);
  EXPECT_DOUBLE_EQ(fix.y_m, 2.0);
}

TEST(FingerprintKnn, ARepeatedBssidCountsItsStrongestReading) {
  FingerprintKnn knn({.k = 1});
  knn.Add(Scan{0.0,
               {{"aa:00:00:00:00:01", "", -40.0, 0.0, 0.0},
                {"aa:00:00:00:00:02", "", -80.0, 0.0, 0.0}}},
          0.0, 0.0);
  knn.Add(Scan{0.0,
               {{"aa:00:00:00:00:01", "", -80.0, 0.0, 0.0},
                {"aa:00:00:00:00:02", "", -40.0, 0.0, 0.0}}},
          20.0, 0.0);
  const Fix fix = knn.Locate(Scan{0.0,
                                  {{"aa:00:00:00:00:01", "", -90.0, 0.0, 0.0},
                                   {"aa:00:00:00:00:02", "", -80.0, 0.0, 0.0},
                                   {"aa:00:00:00:00:01", "", -40.0, 0.0, 0.0}}});
  EXPECT_DOUBLE_EQ(fix.x_m, 0.0);
}

// Leave-one-walk-out against one database (eval-position --knn): the places of the skipped tag
// are neither neighbours nor count in Fix::used, exactly as a database without them.
TEST(FingerprintKnn, ASkippedTagIsLeftOutAsIfNeverAdded) {
  const auto world = testing::GridAps(6, 3, 15.0);
  const WifiObservation extra{"ff:00:00:00:00:01", "", -50.0, 0.0, 0.0};  // only tag 1 hears it
  for (const std::size_t k : {std::size_t{1}, std::size_t{3}}) {
    FingerprintKnn with(Database(world, {.k = k}));  // the grid, tag 0
    const FingerprintKnn without = Database(world, {.k = k});
    std::mt19937 rng(6);
    for (const auto& [x, y] : {std::pair{41.0, 23.0}, {41.2, 23.0}, {41.0, 23.2}}) {
      with.Add(testing::Simulate(world, x, y, 0, 0.0, rng), x, y, 1);
    }
    with.Add(Scan{0.0, {extra}}, 80.0, 40.0, 1);
    Scan scan = testing::Simulate(world, 41.0, 23.0, 0, 0.0, rng);
    scan.observations.push_back(extra);
    const Fix all = with.Locate(scan), skipped = with.Locate(scan, 1);
    const Fix reference = without.Locate(scan);
    ASSERT_TRUE(all.ok && skipped.ok && reference.ok);
    // Tag 1's places near the scan are the most similar: the one at its place, or all three.
    EXPECT_NEAR(all.x_m, k == 1 ? 41.0 : (41.0 + 41.2 + 41.0) / 3.0, 1e-9);
    EXPECT_NEAR(all.y_m, k == 1 ? 23.0 : (23.0 + 23.0 + 23.2) / 3.0, 1e-9);
    EXPECT_EQ(all.used, 19u);
    EXPECT_EQ(skipped.x_m, reference.x_m);
    EXPECT_EQ(skipped.y_m, reference.y_m);
    EXPECT_GT(std::hypot(skipped.x_m - 41.0, skipped.y_m - 23.0), 0.5);  // a grid place's
    EXPECT_EQ(skipped.used, 18u);
    EXPECT_EQ(reference.used, 18u);
    EXPECT_EQ(with.Locate(scan, 0).used, 19u);  // the grid skipped: tag 1 heard all 19
  }
}

TEST(FingerprintKnn, SettingsAreChecked) {
  EXPECT_THROW(FingerprintKnn({.k = 0}), std::invalid_argument);
  EXPECT_THROW(FingerprintKnn({.k = 3, .missing_dbm = NAN}), std::invalid_argument);
}

TEST(FingerprintKnn, SummaryHasNoCoverageWithoutRadii) {
  ScoredFix f;
  f.error_m = 3.0;
  f.fix.r95_m = std::nan("");
  const ErrorSummary s = Summarise({f, f});
  EXPECT_DOUBLE_EQ(s.median_m, 3.0);
  EXPECT_TRUE(std::isnan(s.coverage));
}

}  // namespace
}  // namespace apmap::position
