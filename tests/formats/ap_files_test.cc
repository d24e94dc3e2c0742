#include "apmap/formats/ap_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "apmap/formats/ap_geojson.h"
#include "apmap/formats/parse_error.h"

namespace apmap::formats {
namespace {

TEST(ApTruthFile, ReadsNormalisesAndRoundTrips) {
  std::istringstream in(
      "bssid,x_m,y_m,floor\n00:1A:1E:00:10:01,104,72.5,\n00-1a-1e-00-10-02,104.5,86,3\n\n");
  const auto truth = ReadApTruth(in, "t.csv");
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0].bssid, "00:1a:1e:00:10:01");
  EXPECT_FALSE(truth[0].has_floor);
  EXPECT_TRUE(truth[1].has_floor);
  EXPECT_EQ(truth[1].floor, 3);
  std::ostringstream out;
  WriteApTruth(out, truth);
  EXPECT_EQ(out.str(),
            "bssid,x_m,y_m,floor\n00:1a:1e:00:10:01,104,72.5,\n00:1a:1e:00:10:02,104.5,86,3\n");
  std::istringstream back(out.str());
  EXPECT_EQ(ReadApTruth(back, "u.csv").size(), 2u);
}

TEST(ApTruthFile, FloorColumnOptional) {
  std::istringstream in("x_m,bssid,y_m\n1,00:00:00:00:00:01,2\n");
  const auto truth = ReadApTruth(in, "t.csv");
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_DOUBLE_EQ(truth[0].x_m, 1.0);
}

void ExpectError(const std::string& text, const std::string& fragment) {
  std::istringstream in(text);
  try {
    ReadApTruth(in, "t.csv");
    FAIL() << "no error for: " << text;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ApTruthFile, ClearErrors) {
  ExpectError("", "empty file");
  ExpectError("bssid,x_m\n", "y_m");
  ExpectError("bssid,x_m,y_m\nnot-a-mac,1,2\n", "t.csv:2: bssid");
  ExpectError("bssid,x_m,y_m\n00:00:00:00:00:01,nan,2\n", "x_m");
  ExpectError("bssid,x_m,y_m\n00:00:00:00:00:01,1\n", "expected 3 fields");
  ExpectError("bssid,x_m,y_m\n00:00:00:00:00:01,1,2\n00:00:00:00:00:01,3,4\n", "twice");
  ExpectError("bssid,x_m,y_m,floor\n00:00:00:00:00:01,1,2,1.5\n", "floor");
}

TEST(ApEstimateFile, ExactHeaderAndRoundTrip) {
  ApRecord a;
  a.bssid = "00:1a:1e:00:10:01";
  a.ssid = "office, 2nd";
  a.x_m = 103.5;
  a.y_m = 72.0;
  a.method = "joint";
  a.a_m2 = 12.25;
  a.area95_m2 = 30.5;
  a.r95_m = 3.116;
  a.n_meas = 812;
  a.c_dbm = -38.5;
  a.n = 2.9;
  ApRecord b;
  b.bssid = "02:00:00:00:00:09";
  b.has_floor = true;
  b.floor = -1;
  b.flags = "no_estimate|local_mac";
  std::ostringstream out;
  WriteApEstimates(out, {a, b});
  EXPECT_EQ(out.str(),
            "bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags,c_dbm,n\n"
            "00:1a:1e:00:10:01,\"office, 2nd\",,103.5,72,joint,12.25,30.5,3.116,812,,-38.5,2.9\n"
            "02:00:00:00:00:09,,-1,,,,,,,0,no_estimate|local_mac,,\n");
  std::istringstream in(out.str());
  const auto back = ReadApEstimates(in, "aps.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].ssid, "office, 2nd");
  EXPECT_DOUBLE_EQ(back[0].r95_m, 3.116);
  EXPECT_DOUBLE_EQ(back[0].c_dbm, -38.5);
  EXPECT_DOUBLE_EQ(back[0].n, 2.9);
  EXPECT_TRUE(std::isnan(back[1].n));
  EXPECT_TRUE(back[0].has_position());
  EXPECT_FALSE(back[1].has_position());
  EXPECT_EQ(back[1].floor, -1);
  EXPECT_EQ(back[1].flags, "no_estimate|local_mac");
}

TEST(ApGeoJson, LocalAndGeodetic) {
  ApRecord a;
  a.bssid = "00:00:00:00:00:01";
  a.x_m = 100.0;
  a.y_m = 0.0;
  std::ostringstream local, geo;
  WriteApGeoJson(local, {a}, std::nullopt);
  EXPECT_NE(local.str().find("\"apmap_frame\": \"local\""), std::string::npos);
  WriteApGeoJson(geo, {a}, GeodeticOrigin{55.7, 13.2, 0.0});  // Lund
  const std::string text = geo.str();
  EXPECT_EQ(text.find("apmap_frame"), std::string::npos);
  // 100 m east at 55.7° N is 100/(6.39e6·cos φ)… ≈ 0.00159° of longitude.
  EXPECT_NE(text.find("13.2015"), std::string::npos) << text;
}

TEST(ApGeoJson, PropertiesCarryThePathLossAndNote) {
  ApRecord a;
  a.bssid = "00:00:00:00:00:01";
  a.c_dbm = -41.5;
  a.note = "one AP with 00:00:00:00:00:02";
  const nlohmann::json j = ApRecordJson(a);
  EXPECT_DOUBLE_EQ(j.at("c_dbm").get<double>(), -41.5);
  EXPECT_TRUE(j.at("n").is_null());  // unknown stays null, never NaN in JSON
  EXPECT_EQ(j.at("note"), "one AP with 00:00:00:00:00:02");
}

}  // namespace
}  // namespace apmap::formats
