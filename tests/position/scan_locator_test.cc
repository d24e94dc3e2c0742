// LocateScan on simulated scenes with known answers (seeded): accuracy and calibrated radius,
// an AP that moved, an AP that was removed, negative information, two floors, invariance.
#include "apmap/position/scan_locator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "position/scene.h"

namespace apmap::position {
namespace {

using testing::GridAps;
using testing::MapOf;
using testing::Simulate;
using testing::TrueAp;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

struct Score {
  double median_m = 0.0, p90_m = 0.0, coverage = 0.0;
};

// Phones uniform in [x0, x1] × [y0, y1]; errors of LocateScan against the truth. Each scan's
// readings share an offset N(0, offset_sigma_db²) besides their own shadowing N(0, own_db²);
// by default the world the likelihood assumes (testing::SimulateCorrelated).
Score Simulated(const ApMap& map, const std::vector<TrueAp>& world, double x0, double x1, double y0,
                double y1, int count, unsigned seed, const ScanSettings& settings = {},
                double offset_sigma_db = testing::kHalfShadowingDb,
                double own_db = testing::kHalfShadowingDb) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  std::normal_distribution<double> offset(0.0, 1.0);
  std::vector<double> errors;
  int inside = 0;
  for (int k = 0; k < count; ++k) {
    const double x = ux(rng), y = uy(rng), b = offset_sigma_db * offset(rng);
    const Fix fix = LocateScan(map, Simulate(world, x, y, 0, own_db, rng, -90.0, b), settings);
    EXPECT_TRUE(fix.ok);
    const double e = std::hypot(fix.x_m - x, fix.y_m - y);
    errors.push_back(e);
    inside += e <= fix.r95_m ? 1 : 0;
  }
  std::sort(errors.begin(), errors.end());
  const double p90 = errors[static_cast<std::size_t>(0.9 * (count - 1))];
  return {Median(errors), p90, static_cast<double>(inside) / count};
}

// A 120 × 75 m floor with an AP every 15 m, map positions off by σ = 1 m per axis (r95 2.45 m),
// 6 dB shadowing of which half the variance is common to the scan (4.24 dB each), as the
// likelihood assumes: metre-level fixes and an honest radius.
TEST(LocateScan, AccurateAndCalibratedOnAGridOfAps) {
  const std::vector<TrueAp> world = GridAps(8, 5, 15.0);
  std::vector<MapAp> rows = MapOf(world, 2.448, false);
  std::mt19937 rng(7);
  std::normal_distribution<double> off(0.0, 1.0);
  for (MapAp& a : rows) a.x_m += off(rng), a.y_m += off(rng);
  const ApMap map(rows);
  const Score s = Simulated(map, world, 5.0, 115.0, 5.0, 70.0, 300, 11);
  std::printf("grid, 4.2 dB scan offsets: median %.2f m, p90 %.2f m, %.0f %% inside r95\n",
              s.median_m, s.p90_m, 100.0 * s.coverage);
  EXPECT_LT(s.median_m, 4.0);
  EXPECT_GT(s.coverage, 0.90);
  EXPECT_LE(s.coverage, 1.0);
}

// The same floor. Scans whose readings share half their shadowing (ρ = 0.5): the independent
// model (ρ = 0) takes a common +4 dB for "closer to every AP" and its radius, narrowed by
// readings that are not independent, misses the truth; marginalising the offset is better on
// both counts. Scans with independent readings: the marginalised model gives up part of the
// readings' common level (a bounded loss).
TEST(LocateScan, AScanOffsetIsMarginalised) {
  const std::vector<TrueAp> world = GridAps(8, 5, 15.0);
  const ApMap map(MapOf(world, 2.448, false));
  ScanSettings marginalised, independent;
  marginalised.scale_by_misfit = false;  // the likelihood's own radii (the scale would widen
  independent.scale_by_misfit = false;   // the independent model's: TheRadiusGrowsWith…)
  independent.likelihood.shadowing_correlation = 0.0;
  const Score with = Simulated(map, world, 5.0, 115.0, 5.0, 70.0, 200, 13, marginalised);
  const Score without = Simulated(map, world, 5.0, 115.0, 5.0, 70.0, 200, 13, independent);
  std::printf("rho 0.5: marginalised %.2f / %.2f m, %.0f %%; independent %.2f / %.2f m, %.0f %%\n",
              with.median_m, with.p90_m, 100.0 * with.coverage, without.median_m, without.p90_m,
              100.0 * without.coverage);
  EXPECT_LT(with.median_m, 0.9 * without.median_m);
  EXPECT_GT(with.coverage, without.coverage + 0.1);
  const Score clean = Simulated(map, world, 5.0, 115.0, 5.0, 70.0, 200, 17, {}, 0.0, 6.0);
  const Score clean_independent =
      Simulated(map, world, 5.0, 115.0, 5.0, 70.0, 200, 17, independent, 0.0, 6.0);
  std::printf("no offsets: marginalised %.2f m, %.0f %%; independent %.2f m, %.0f %%\n",
              clean.median_m, 100.0 * clean.coverage, clean_independent.median_m,
              100.0 * clean_independent.coverage);
  // The model then takes 4.24 dB per reading where the world has 6: over-confident in each
  // reading, not in the scan (the coverage holds).
  EXPECT_LT(clean.median_m, 1.5 * clean_independent.median_m);
  EXPECT_GT(clean.coverage, 0.90);
}

// A map whose APs are all off by the same 12 m (a survey's dead-reckoning drift is shared by
// the APs placed from one stretch of the walk), each AP's r95 saying so (2.448 · 12 m). The
// likelihood treats the APs' errors as independent and averages them down; the fix inherits
// the common shift whole, which the radius's common map term (σ̄_p) carries.
TEST(LocateScan, TheRadiusCarriesTheMapsCommonError) {
  const std::vector<TrueAp> world = GridAps(8, 5, 15.0);
  std::vector<MapAp> rows = MapOf(world, 2.448 * 12.0, false);
  for (MapAp& a : rows) a.x_m += 12.0;
  const ApMap map(rows);
  ScanSettings independent_map;
  independent_map.map_error_common = false;
  const Score with = Simulated(map, world, 10.0, 110.0, 10.0, 65.0, 200, 23);
  const Score without = Simulated(map, world, 10.0, 110.0, 10.0, 65.0, 200, 23, independent_map);
  std::printf(
      "common 12 m map error: median %.2f m, %.0f %% inside r95 (%.0f %% without the term)\n",
      with.median_m, 100.0 * with.coverage, 100.0 * without.coverage);
  EXPECT_GT(with.coverage, 0.90);
  EXPECT_LT(without.coverage, with.coverage - 0.1);
}

// A map that claims more than it knows: the floor's east half was never walked, so its APs
// were placed at the survey's edge (x = 60 m plus a third of their true distance beyond it:
// heard from one side, pulled towards the walked part), each r95 saying 2.45 m. Phones in the
// east half: the fix is pulled towards the edge, and only the readings' misfit there (χ²/ν > 1)
// can say so: the PDG scale factor widens those radii. On the map's own world χ²/ν stays near 1
// (the scale is not a blanket inflation).
TEST(LocateScan, TheRadiusGrowsWithTheScansMisfit) {
  const std::vector<TrueAp> world = GridAps(8, 5, 15.0);
  std::vector<MapAp> rows = MapOf(world, 2.448, false);
  for (MapAp& a : rows) a.x_m = std::min(a.x_m, 60.0);
  const ApMap wrong(rows);
  ScanSettings unscaled;
  unscaled.scale_by_misfit = false;
  const Score with = Simulated(wrong, world, 85.0, 110.0, 10.0, 65.0, 200, 31);
  const Score without = Simulated(wrong, world, 85.0, 110.0, 10.0, 65.0, 200, 31, unscaled);
  std::printf("east half unsurveyed: median %.2f m, %.0f %% inside r95 (%.0f %% unscaled)\n",
              with.median_m, 100.0 * with.coverage, 100.0 * without.coverage);
  EXPECT_LT(without.coverage, 0.6);
  EXPECT_GT(with.coverage, without.coverage + 0.2);

  // The flag: χ² beyond its 99 % quantile. Often in the unsurveyed half, rarely where the map
  // is right.
  const ApMap right(MapOf(world, 2.448, false));
  std::mt19937 scans(37);
  std::vector<double> chi2;
  int flagged_right = 0, flagged_wrong = 0;
  for (int k = 0; k < 100; ++k) {
    const Fix fix = LocateScan(right, testing::SimulateCorrelated(world, 10.0 + k, 40.0, 0, scans));
    chi2.push_back(fix.reduced_chi2);
    flagged_right += (fix.flags & kFixMapMisfit) != 0 ? 1 : 0;
    const Fix east = LocateScan(
        wrong, testing::SimulateCorrelated(world, 85.0 + 0.25 * k, 10.0 + 0.55 * k, 0, scans));
    flagged_wrong += (east.flags & kFixMapMisfit) != 0 ? 1 : 0;
  }
  std::printf("map right: median chi2/nu %.2f, %d of 100 flagged; east half: %d of 100\n",
              Median(chi2), flagged_right, flagged_wrong);
  EXPECT_GT(Median(chi2), 0.5);
  EXPECT_LT(Median(chi2), 1.3);
  EXPECT_LE(flagged_right, 5);
  EXPECT_GE(flagged_wrong, 15);  // 24 of 100 (seeded)
}

// One AP's map position is 40 m from where it is (replaced, moved to another room), APs every
// 25 m (a phone hears ~6). Phones within 10 m of its true place: the mixture keeps the fix; a
// pure Gaussian likelihood is dragged towards the map's place (its median and p90 are larger).
TEST(LocateScan, AnApThatMovedIsOutvoted) {
  const std::vector<TrueAp> world = GridAps(8, 5, 25.0);
  std::vector<MapAp> rows = MapOf(world, 2.448, false);
  rows[19].x_m += 40.0;  // the AP at (87.5, 62.5) is in the map at (127.5, 62.5)
  const ApMap map(rows);
  ScanSettings gaussian;
  gaussian.likelihood.outlier_fraction = 1e-12;
  const Score robust = Simulated(map, world, 77.5, 97.5, 52.5, 72.5, 200, 3);
  const Score plain = Simulated(map, world, 77.5, 97.5, 52.5, 72.5, 200, 3, gaussian);
  EXPECT_LT(robust.median_m, 0.9 * plain.median_m);
  EXPECT_LT(robust.p90_m, 0.85 * plain.p90_m);
  EXPECT_GT(robust.coverage, 0.9);
}

// An AP of the map was switched off: never heard. Its silence is negative information that
// pushes fixes away from it; the miss probability q bounds that push (with q → 0 the fixes
// near it are pushed away).
TEST(LocateScan, AMissingApCostsLittle) {
  std::vector<TrueAp> world = GridAps(8, 5, 15.0);
  const ApMap map(MapOf(world, 2.448, false));
  world[19].c_dbm = -300.0;  // off: never above the threshold
  ScanSettings strict;
  strict.likelihood.miss_probability = 1e-9;
  const Score robust = Simulated(map, world, 45.0, 60.0, 30.0, 45.0, 100, 5);
  const Score certain = Simulated(map, world, 45.0, 60.0, 30.0, 45.0, 100, 5, strict);
  EXPECT_LT(robust.median_m, 4.5);
  EXPECT_LT(robust.median_m, 0.8 * certain.median_m);
}

// Two APs on a line hear the phone at (10, 10) exactly as its mirror image (10, −10). Three weak
// APs (C = −55 dBm: audible to ~15 m) at y = −15 m are not heard: they would be at the mirror
// image (≈ 5 m away, −76 dBm), not at (10, 10) (≈ 25 m, −97 dBm). Each silence is worth a
// factor ≈ 0.9 / q = 4.5 (q = 0.2 bounds it), three of them ≈ 90.
TEST(LocateScan, NegativeInformationResolvesTheMirrorImage) {
  std::vector<TrueAp> world = {{0.0, 0.0}, {20.0, 0.0}, {0.0, -15.0}, {10.0, -15.0}, {20.0, -15.0}};
  world[2].c_dbm = world[3].c_dbm = world[4].c_dbm = -55.0;
  const ApMap map(MapOf(world, 1.0, false));
  Scan scan;
  for (int k = 0; k < 2; ++k) {
    const double d = std::sqrt(10.0 * 10.0 + 10.0 * 10.0 + 1.0);
    scan.observations.push_back({testing::Bssid(k), "", -35.0 - 30.0 * std::log10(d), 0.0, 0.0});
  }
  ScanSettings without;
  without.negative_information = false;
  const Fix blind = LocateScan(map, scan, without);
  const Fix fix = LocateScan(map, scan);
  ASSERT_TRUE(fix.ok);
  EXPECT_LT(std::abs(blind.y_m), 3.0);  // the mean of two equal modes
  EXPECT_NEAR(fix.x_m, 10.0, 2.0);
  EXPECT_NEAR(fix.y_m, 10.0, 3.0);
  EXPECT_EQ(fix.unheard, 3u);
}

// The same AP layout on floors 1 and 2 (shifted by 7 m); a phone on either floor hears both,
// the other floor 15 dB weaker: the floor is chosen right and confidently.
TEST(LocateScan, ChoosesTheFloorWithTheMostEvidence) {
  std::vector<TrueAp> world = GridAps(6, 4, 15.0, 1);
  for (TrueAp a : GridAps(6, 4, 15.0, 2)) {
    a.x_m += 7.0;
    world.push_back(a);
  }
  const ApMap map(MapOf(world, 2.448, true));
  ASSERT_EQ(map.floors(), (std::vector<int>{1, 2}));
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ux(5.0, 85.0), uy(5.0, 55.0);
  int right = 0;
  std::vector<double> errors;
  for (int k = 0; k < 100; ++k) {
    const int floor = 1 + k % 2;
    const double x = ux(rng), y = uy(rng);
    const Fix fix = LocateScan(map, testing::SimulateCorrelated(world, x, y, floor, rng));
    ASSERT_TRUE(fix.ok);
    EXPECT_TRUE(fix.has_floor);
    right += fix.floor == floor ? 1 : 0;
    if (fix.floor == floor) errors.push_back(std::hypot(fix.x_m - x, fix.y_m - y));
  }
  EXPECT_GE(right, 98);
  EXPECT_LT(Median(errors), 4.0);
}

// Moving the whole scene moves the fix by the same amount (the search grid is anchored to the
// heard APs' box, so the cells move with it).
TEST(LocateScan, InvariantToTranslatingTheScene) {
  std::vector<TrueAp> world = GridAps(4, 3, 15.0);
  std::mt19937 rng(23);
  const Scan scan = Simulate(world, 21.0, 17.0, 0, 6.0, rng);
  const Fix a = LocateScan(ApMap(MapOf(world, 3.0, false)), scan);
  for (TrueAp& ap : world) ap.x_m += 1024.0, ap.y_m -= 512.0;
  const Fix b = LocateScan(ApMap(MapOf(world, 3.0, false)), scan);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NEAR(b.x_m - a.x_m, 1024.0, 1e-6);
  EXPECT_NEAR(b.y_m - a.y_m, -512.0, 1e-6);
  EXPECT_NEAR(b.r95_m, a.r95_m, 1e-6);
}

TEST(LocateScan, NoMapApsGivesNoFix) {
  const ApMap map(MapOf(GridAps(2, 2, 10.0), 3.0, false));
  Scan scan;
  scan.observations.push_back({"0a:00:00:00:00:01", "", -50.0, 0.0, 0.0});
  const Fix fix = LocateScan(map, scan);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.flags, kFixNoMapAps);
  EXPECT_EQ(FixFlagNames(fix.flags), "no_map_aps");
  EXPECT_EQ(FixFlagNames(kFixSingleAp | kFixUnknownFloor), "single_ap|unknown_floor");
  EXPECT_EQ(FixFlagNames(kFixMapMisfit), "map_misfit");
}

// Readings of several BSSIDs of one physical AP count once: three radios at one place give the
// same fix as one of them.
TEST(LocateScan, BssidsOfOneSiteCountOnce) {
  std::vector<TrueAp> world = GridAps(3, 3, 15.0);
  std::vector<MapAp> rows = MapOf(world, 2.0, false);
  std::mt19937 rng(29);
  Scan scan = Simulate(world, 12.0, 20.0, 0, 6.0, rng);
  const Fix one = LocateScan(ApMap(rows), scan);
  for (int copy = 0; copy < 2; ++copy) {
    MapAp twin = rows[0];
    twin.bssid = testing::Bssid(100 + copy);
    rows.push_back(twin);
    for (const WifiObservation& o : std::vector<WifiObservation>(scan.observations)) {
      if (o.bssid == testing::Bssid(0)) scan.observations.push_back({twin.bssid, "", o.rssi_dbm});
    }
  }
  const Fix three = LocateScan(ApMap(rows), scan);
  EXPECT_NEAR(three.x_m, one.x_m, 1e-9);
  EXPECT_NEAR(three.y_m, one.y_m, 1e-9);
  EXPECT_EQ(three.sites, one.sites);
  EXPECT_EQ(three.used, one.used + 2);
}

TEST(LocateScan, RejectsInvalidSettings) {
  const ApMap map(MapOf(GridAps(2, 2, 10.0), 3.0, false));
  ScanSettings s;
  s.res_m = 5.0;  // coarser than coarse_m
  EXPECT_THROW(LocateScan(map, Scan{}, s), std::invalid_argument);
  s = {};
  s.likelihood.outlier_fraction = 1.0;
  EXPECT_THROW(LocateScan(map, Scan{}, s), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::position

namespace apmap::position {
namespace {

// Absurd but finite inputs (an r95 of 1e300 m, a reading 1e300 s old, C = 1e300 dBm) give a
// finite fix instead of inf/inf = NaN; positions beyond 100 km are refused by the map.
TEST(LocateScan, ExtremeValuesGiveAFiniteFix) {
  std::vector<MapAp> rows = MapOf(GridAps(3, 3, 10.0), 3.0, false);
  rows[0].r95_m = 1e300;
  rows[1].c_dbm = 1e300;
  const ApMap map(rows);
  Scan scan;
  scan.observations.push_back({testing::Bssid(0), "", -50.0, 0.0, 1e300});
  scan.observations.push_back({testing::Bssid(1), "", -1e300, 0.0, 0.0});
  scan.observations.push_back({testing::Bssid(2), "", -60.0, 0.0, 0.0});
  const Fix fix = LocateScan(map, scan);
  ASSERT_TRUE(fix.ok);
  EXPECT_TRUE(std::isfinite(fix.x_m) && std::isfinite(fix.y_m) && std::isfinite(fix.r95_m));
  rows[2].x_m = 2e5;
  EXPECT_THROW(ApMap{rows}, std::invalid_argument);
}

}  // namespace
}  // namespace apmap::position
