// formats/aps/ap_result_files.h and formats/plots/ap_result_heatmap.h: locate's results as AP file
// rows and heatmap figures.
#include "apmap/formats/aps/ap_result_files.h"

#include <gtest/gtest.h>

#include <cmath>

#include "apmap/formats/plots/ap_result_heatmap.h"
#include "apmap/locate/hygiene.h"

namespace apmap::formats {
namespace {

locate::ApResult Result(bool positioned) {
  locate::ApResult r;
  r.bssid = "00:11:22:33:44:55";
  r.ssid = "lab";
  r.floor = 3;
  r.has_floor = true;
  r.has_position = positioned;
  r.x_m = 1.5;
  r.y_m = -2.0;
  r.method = locate::Method::kJoint;
  r.a_m2 = 4.0;
  r.r95_m = 2.5;
  r.n_meas = 17;
  r.flags = locate::kFlagBadRssi | locate::kFlagFallback;
  r.c_dbm = -41.0;
  r.note = "why";
  return r;
}

TEST(ToApRecord, FieldByField) {
  const ApRecord rec = ToApRecord(Result(true));
  EXPECT_EQ(rec.bssid, "00:11:22:33:44:55");
  EXPECT_EQ(rec.floor, 3);
  EXPECT_TRUE(rec.has_floor);
  EXPECT_EQ(rec.x_m, 1.5);
  EXPECT_EQ(rec.y_m, -2.0);
  EXPECT_EQ(rec.n_meas, 17u);
  EXPECT_EQ(rec.flags, "bad_rssi|fallback");
  EXPECT_EQ(rec.c_dbm, -41.0);
  EXPECT_EQ(rec.note, "why");
  // Without a position the row's x, y stay empty whatever the result holds.
  EXPECT_FALSE(ToApRecord(Result(false)).has_position());
  EXPECT_EQ(ToApRecords({Result(true), Result(false)}).size(), 2u);
}

TEST(ToEstimatedAps, FromRowsAndFromResults) {
  const auto from_rows = ToEstimatedAps(std::vector<ApRecord>{ToApRecord(Result(false))});
  ASSERT_EQ(from_rows.size(), 1u);
  EXPECT_TRUE(std::isnan(from_rows[0].x_m));
  EXPECT_EQ(from_rows[0].r95_m, 2.5);
  const auto from_results = ToEstimatedAps(std::vector<locate::ApResult>{Result(true)});
  EXPECT_EQ(from_results[0].x_m, 1.5);
  const auto known = ToKnownAps({{"aa:bb:cc:dd:ee:ff", 3.0, 4.0, 0, false}});
  ASSERT_EQ(known.size(), 1u);
  EXPECT_EQ(known[0].bssid, "aa:bb:cc:dd:ee:ff");
  EXPECT_EQ(known[0].y_m, 4.0);
}

TEST(ApHeatmapSpec, NormalisedGridAndMarkers) {
  locate::ApResult r = Result(true);
  r.grid.spec = {10.0, 20.0, 0.5, 2, 1};
  r.grid.values = {1.0, 3.0};
  locate::Reading m;
  m.x_m = 7.0;
  m.y_m = 8.0;
  r.used = {m};
  const HeatmapSpec spec = ApHeatmapSpec(r, locate::GridDomain::kProbability, {{5.0, 6.0}});
  EXPECT_EQ(spec.title, "00:11:22:33:44:55 lab (joint)");
  EXPECT_EQ(spec.x0_m, 10.0);
  EXPECT_EQ(spec.res_m, 0.5);
  EXPECT_EQ(spec.nx, 2);
  EXPECT_EQ(spec.values, (std::vector<double>{1.0 / 3.0, 1.0}));
  EXPECT_EQ(spec.meas_x_m, (std::vector<double>{7.0}));
  EXPECT_EQ(spec.est_y_m, -2.0);
  ASSERT_TRUE(spec.truth);
  EXPECT_EQ(spec.truth->first, 5.0);
}

}  // namespace
}  // namespace apmap::formats
