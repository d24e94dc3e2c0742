#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "apmap/locate/baselines.h"
#include "apmap/locate/hygiene.h"

namespace apmap::locate {
namespace {

Measurement M(double x, double y, double rssi, double t = 0.0) {
  Measurement m;
  m.x_m = x;
  m.y_m = y;
  m.rssi_dbm = rssi;
  m.t_s = t;
  return m;
}

TEST(Baselines, StrongestReadingsSelectsWithoutSortingEverything) {
  // RSSI −50 … −99 in a shuffled order, plus ties at −52: the 3 strongest in RSSI order, the
  // earlier of two equal readings first (as a stable sort keeps them).
  std::vector<Measurement> m;
  for (int k = 0; k < 50; ++k) {
    Measurement a;
    a.rssi_dbm = -50.0 - static_cast<double>((k * 17) % 50);
    a.x_m = static_cast<double>(k);
    m.push_back(a);
  }
  Measurement tie;
  tie.rssi_dbm = -52.0;
  tie.x_m = 100.0;
  m.push_back(tie);
  const std::vector<Measurement> top = StrongestReadings(m, 3);
  ASSERT_EQ(top.size(), 3u);
  EXPECT_DOUBLE_EQ(top[0].rssi_dbm, -50.0);
  EXPECT_DOUBLE_EQ(top[1].rssi_dbm, -51.0);
  EXPECT_DOUBLE_EQ(top[2].rssi_dbm, -52.0);
  EXPECT_NE(top[2].x_m, 100.0);  // the first −52 in input order, not the appended one
  EXPECT_TRUE(StrongestReadings(m, 0).empty());
  EXPECT_EQ(StrongestReadings(m, 100).size(), m.size());
}

TEST(Baselines, StrongestAveragesTies) {
  const std::vector<Measurement> v{M(0, 0, -70), M(2, 0, -50), M(4, 2, -50), M(9, 9, -80)};
  const PointEstimate p = StrongestSample(v);
  ASSERT_TRUE(p.ok);
  EXPECT_DOUBLE_EQ(p.x_m, 3.0);
  EXPECT_DOUBLE_EQ(p.y_m, 1.0);
  EXPECT_FALSE(StrongestSample(std::span<const Measurement>{}).ok);
}

TEST(Baselines, IchnaeaWeightKnownValues) {
  // ((1/(s − 20)²)·10⁴)²: s = −80 → (10⁴/10⁴)² = 1; s = −30 → (10⁴/2500)² = 16.
  EXPECT_DOUBLE_EQ(IchnaeaSignalWeight(-80.0), 1.0);
  EXPECT_DOUBLE_EQ(IchnaeaSignalWeight(-30.0), 16.0);
  EXPECT_DOUBLE_EQ(IchnaeaSignalWeight(5.0), IchnaeaSignalWeight(-1.0));  // clamped
  const std::vector<Measurement> v{M(0, 0, -80), M(10, 0, -30)};
  const PointEstimate c = WeightedCentroid(v);
  EXPECT_NEAR(c.x_m, 10.0 * 16.0 / 17.0, 1e-12);
  const PointEstimate b = BoundingBoxCentre(v);
  EXPECT_DOUBLE_EQ(b.x_m, 5.0);
  EXPECT_DOUBLE_EQ(b.y_m, 0.0);
}

TEST(Hygiene, NamesAndMacs) {
  EXPECT_TRUE(IsNomapSsid("Home_nomap"));
  EXPECT_FALSE(IsNomapSsid("_nomapX"));
  EXPECT_TRUE(IsLocallyAdministered("02:00:00:00:00:01"));
  EXPECT_TRUE(IsLocallyAdministered("da:a1:19:00:00:01"));
  EXPECT_FALSE(IsLocallyAdministered("00:1a:1e:00:10:01"));
  EXPECT_FALSE(IsLocallyAdministered("zz"));
  EXPECT_EQ(FlagsToString(kFlagFewScans | kFlagLocalMac), "few_scans|local_mac");
  EXPECT_EQ(FlagsFromString("few_scans|local_mac|bogus"), kFlagFewScans | kFlagLocalMac);
  EXPECT_EQ(FlagsToString(0), "");
}

TEST(Hygiene, UsableMeasurements) {
  EXPECT_TRUE(IsUsableMeasurement(M(0, 0, -60)));
  EXPECT_FALSE(IsUsableMeasurement(M(0, 0, 0.0)));
  EXPECT_FALSE(IsUsableMeasurement(M(0, 0, 12.0)));
  EXPECT_FALSE(IsUsableMeasurement(M(0, std::nan(""), -60)));
  EXPECT_FALSE(IsUsableMeasurement(M(0, 0, std::nan(""))));
  // Outside the site extent (issue 9: one x of 1e308 made the centroid print 300 digits).
  EXPECT_FALSE(IsUsableMeasurement(M(1e308, 0, -60)));
  EXPECT_FALSE(IsUsableMeasurement(M(0, -1.5e5, -60)));
  EXPECT_TRUE(IsUsableMeasurement(M(-9.9e4, 9.9e4, -60)));
}

TEST(Hygiene, FewScansAndSpread) {
  const HygieneSettings s;
  const std::vector<Measurement> two{M(0, 0, -60, 1), M(1, 0, -61, 2)};
  EXPECT_EQ(HygieneFlags(two, "00:00:00:00:00:01", s), kFlagFewScans);
  const std::vector<Measurement> far{M(0, 0, -60, 1), M(200, 200, -61, 2), M(5, 5, -62, 3)};
  EXPECT_EQ(HygieneFlags(far, "02:00:00:00:00:01", s), kFlagSpread | kFlagLocalMac);
}

}  // namespace
}  // namespace apmap::locate
