#include "apmap/formats/datasets/ble_datasets.h"

#include <gtest/gtest.h>

#include <sstream>

#include "formats/parse_error_of.h"
#include "test_data.h"

namespace apmap::formats {
namespace {

TEST(UjiBle, SmallInline) {
  std::istringstream rss("-70,100\n100,-55\n3,100\n");
  std::istringstream crd("1.0,2.0\n3.0,4.0\n5.0,6.0\n");
  std::istringstream tms("2000000000,0\n0,3000000000\n1,0\n");
  std::istringstream dep("id,x,y\nB1,0.5,0.5\nB2,9.5,9.5\n");
  const ConvertedDataSet d = ParseUjiBle(rss, crd, &tms, dep, "geo");
  ASSERT_EQ(d.measurements.size(), 3u);
  ASSERT_EQ(d.truth.size(), 2u);
  EXPECT_EQ(d.truth[1].bssid, "00:0b:1e:01:02:02");
  EXPECT_DOUBLE_EQ(d.truth[1].x_m, 9.5);
  EXPECT_DOUBLE_EQ(d.measurements[0].rssi_dbm, -70.0);
  EXPECT_DOUBLE_EQ(d.measurements[0].t_s, 2.0);
  EXPECT_EQ(d.measurements[1].bssid, d.truth[1].bssid);
  EXPECT_DOUBLE_EQ(d.measurements[1].y_m, 4.0);
  EXPECT_DOUBLE_EQ(d.measurements[2].rssi_dbm, 3.0);  // kept: locate flags it
  EXPECT_EQ(d.measurements[0].ssid, "B1");
}

TEST(UjiBle, MismatchedFilesAreErrors) {
  std::istringstream rss("-70,100\n");
  std::istringstream crd("1.0,2.0\n3.0,4.0\n");
  std::istringstream dep("id,x,y\nB1,0.5,0.5\nB2,9.5,9.5\n");
  EXPECT_THROW(ParseUjiBle(rss, crd, nullptr, dep, "lib"), ParseError);
  std::istringstream rss2("-70,100,-60\n");
  std::istringstream crd2("1.0,2.0\n");
  std::istringstream dep2("id,x,y\nB1,0.5,0.5\nB2,9.5,9.5\n");
  EXPECT_THROW(ParseUjiBle(rss2, crd2, nullptr, dep2, "lib"), ParseError);
}

TEST(KolakowskiBle, SmallInline) {
  std::istringstream df(
      ",ts,x,heading,y,rssi_1,rssi_2\n0,1.5e18,1.0,0.3,2.0,-54.5,\n1,1.6e18,3,0,4,,-60\n");
  std::istringstream anchors("id,x,y,z\n1,5.48,2.41,2.08\n2,0.79,6.75,2.62\n");
  const ConvertedDataSet d = ParseKolakowskiBle(df, anchors, "df.csv");
  ASSERT_EQ(d.measurements.size(), 2u);
  EXPECT_DOUBLE_EQ(d.measurements[0].rssi_dbm, -54.5);
  EXPECT_DOUBLE_EQ(d.measurements[0].t_s, 1.5e9);
  EXPECT_EQ(d.measurements[1].bssid, d.truth[1].bssid);
  EXPECT_DOUBLE_EQ(d.measurements[1].y_m, 4.0);
  std::istringstream bad(",ts,x,y,rssi_1\n0,1,2,3,oops\n");
  std::istringstream anchors2("id,x,y,z\n1,5.48,2.41,2.08\n");
  EXPECT_THROW(ParseKolakowskiBle(bad, anchors2, "bad.csv"), ParseError);
}

TEST(KolakowskiBle, DuplicateAnchorIdIsAnError) {
  // Two rows for anchor 1: which position is the truth of rssi_1 is ambiguous.
  std::istringstream df(",ts,x,y,rssi_1\n0,1,2,3,-50\n");
  std::istringstream anchors("id,x,y,z\n1,5.48,2.41,2.08\n2,0.79,6.75,2.62\n1,9,9,2\n");
  EXPECT_EQ(testing::ParseErrorOf([&] { ParseKolakowskiBle(df, anchors, "df.csv"); }),
            "anchors.csv:4: duplicate id '1' (listed on line 2 too)");
  std::istringstream df2(",ts,x,rssi_1,y,rssi_1\n0,1,2,-50,3,-60\n");
  std::istringstream anchors2("id,x,y,z\n1,5.48,2.41,2.08\n");
  EXPECT_EQ(testing::ParseErrorOf([&] { ParseKolakowskiBle(df2, anchors2, "df.csv"); }),
            "df.csv:1: duplicate column 'rssi_1' in header (columns 4 and 6): which one holds "
            "the data is ambiguous");
}

TEST(UjiBle, DuplicateBeaconIdIsAnError) {
  std::istringstream rss("-70,100\n");
  std::istringstream crd("1.0,2.0\n");
  std::istringstream dep("id,x,y\nB1,0.5,0.5\nB1,9.5,9.5\n");
  EXPECT_EQ(testing::ParseErrorOf([&] { ParseUjiBle(rss, crd, nullptr, dep, "geo"); }),
            "dep/geo.csv:3: duplicate id 'B1' (listed on line 2 too)");
}

TEST(UjiBle, RealDataSetConverts) {
  APMAP_REQUIRE_SHARED_DATA("uji-ble/UJI_BLE_DB");
  const ConvertedDataSet lib = ReadUjiBle(apmap::testing::SharedDataPath("uji-ble"), "lib");
  EXPECT_EQ(lib.truth.size(), 24u);
  EXPECT_EQ(lib.measurements.size(), 25419u);
  const ConvertedDataSet geo = ReadUjiBle(apmap::testing::SharedDataPath("uji-ble"), "geo");
  EXPECT_EQ(geo.truth.size(), 22u);
  EXPECT_EQ(geo.measurements.size(), 20108u);
}

TEST(KolakowskiBle, RealDataSetConverts) {
  APMAP_REQUIRE_SHARED_DATA("kolakowski-ble/anchors.csv");
  const ConvertedDataSet d = ReadKolakowskiBle(apmap::testing::SharedDataPath("kolakowski-ble"));
  EXPECT_EQ(d.truth.size(), 6u);
  EXPECT_EQ(d.measurements.size(), 22277u);
}

}  // namespace
}  // namespace apmap::formats
