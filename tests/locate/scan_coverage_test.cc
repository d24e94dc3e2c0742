#include "apmap/locate/scan_coverage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace apmap::locate {
namespace {

Measurement At(double x, double y, double rssi = -70.0, int floor = 0, bool has_floor = false) {
  Measurement m;
  m.x_m = x;
  m.y_m = y;
  m.rssi_dbm = rssi;
  m.floor = floor;
  m.has_floor = has_floor;
  return m;
}

// A 10-cell corridor (2 m cells, y = 1) walked by one AP heard everywhere; another BSSID heard
// only in cells 0–2: its misses are cells 3…, within the margin, nearest first when capped.
TEST(ScanCoverage, MissesAreScannedCellsNeverHeardNearby) {
  ScanCoverage coverage(2.0);
  std::vector<Measurement> everywhere;
  for (int c = 0; c < 10; ++c) everywhere.push_back(At(2.0 * c + 1.0, 1.0));
  everywhere.push_back(At(5.0, 1.0, -70.0, 1, true));  // another floor: never a miss here
  coverage.Add(everywhere);
  const std::vector<Measurement> own = {At(1.0, 1.0, -50.0), At(3.0, 1.0), At(5.2, 1.0)};
  coverage.Add(own);
  const auto all = coverage.MissesOf(own, 100.0, 100);
  ASSERT_EQ(all.size(), 7u);  // cells 3 … 9
  for (const MissPoint& p : all) {
    EXPECT_GT(p.x, 6.0);
    EXPECT_DOUBLE_EQ(p.y, 1.0);
  }
  const auto near = coverage.MissesOf(own, 100.0, 2);  // the two nearest the strongest (x = 1)
  ASSERT_EQ(near.size(), 2u);
  EXPECT_DOUBLE_EQ(std::min(near[0].x, near[1].x), 7.0);
  EXPECT_DOUBLE_EQ(std::max(near[0].x, near[1].x), 9.0);
  EXPECT_EQ(coverage.MissesOf(own, 4.0, 100).size(), 2u);  // bbox x ≤ 5.2, + 4 m: cells at 7, 9
  EXPECT_TRUE(coverage.MissesOf({}, 10.0, 10).empty());
  EXPECT_THROW(ScanCoverage(0.0), std::invalid_argument);
}

TEST(ScanCoverage, ReceiverFloorIsTheFirstPercentile) {
  std::vector<Measurement> m;
  for (int k = 0; k <= 100; ++k) m.push_back(At(0.0, 0.0, -100.0 + 0.5 * k));
  EXPECT_DOUBLE_EQ(ReceiverFloorDbm(m), -99.5);
  EXPECT_TRUE(std::isnan(ReceiverFloorDbm(std::vector<double>{})));
}

}  // namespace
}  // namespace apmap::locate
