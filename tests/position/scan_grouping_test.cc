#include "apmap/position/scan_grouping.h"

#include <gtest/gtest.h>

namespace apmap::position {
namespace {

Measurement Row(double t, const char* bssid, double rssi, double x, const char* device = "") {
  Measurement m;
  m.t_s = t;
  m.bssid = bssid;
  m.rssi_dbm = rssi;
  m.x_m = x;
  m.y_m = 2.0;
  m.device = device;
  return m;
}

// Rows of one (device, time, place) are one scan; out of order input comes out in time order.
TEST(GroupMeasurementsIntoScans, SameTimeAndPlaceIsOneScan) {
  const std::vector<Measurement> rows = {
      Row(2.0, "00:00:00:00:00:01", -60, 5.0), Row(1.0, "00:00:00:00:00:01", -50, 4.0),
      Row(1.0, "00:00:00:00:00:02", -70, 4.0), Row(1.0, "00:00:00:00:00:02", -71, 4.0, "B"),
      Row(2.0, "00:00:00:00:00:03", -80, 5.0)};
  const auto scans = GroupMeasurementsIntoScans(rows);
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_DOUBLE_EQ(scans[0].scan.t_s, 1.0);
  EXPECT_EQ(scans[0].device, "");
  ASSERT_EQ(scans[0].scan.observations.size(), 2u);
  EXPECT_EQ(scans[0].scan.observations[1].bssid, "00:00:00:00:00:02");
  EXPECT_EQ(scans[1].device, "B");
  EXPECT_EQ(scans[2].scan.observations.size(), 2u);
  EXPECT_DOUBLE_EQ(scans[2].x_m, 5.0);
  EXPECT_DOUBLE_EQ(scans[2].scan.observations[1].rssi_dbm, -80.0);
}

}  // namespace
}  // namespace apmap::position
