#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "apmap/formats/track/geojson.h"
#include "apmap/formats/track/step_events_csv.h"
#include "apmap/formats/track/trajectory_csv.h"

namespace apmap::formats {
namespace {

TEST(TrajectoryCsv, WriteThenRead) {
  const std::vector<TrajectoryRow> rows = {{0.0, 0.0, 0.0, 1.5707963267948966, 0.0, 0},
                                           {0.62, 0.1, 0.71, 1.4, 0.11, 1},
                                           {1574155838.741, -3.25, 1.0 / 3.0, -3.1, 2.5, 12}};
  std::ostringstream out;
  WriteTrajectoryCsv(out, rows);
  EXPECT_EQ(out.str().substr(0, out.str().find('\n', 40) + 1),
            "t_s,x_m,y_m,heading_rad,e_m,steps\n0,0,0,1.5707963267948966,0,0\n");
  std::istringstream in(out.str());
  ParseReport report;
  const auto back = ReadTrajectoryCsv(in, "traj.csv", &report);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].t_s, 1574155838.741);
  EXPECT_EQ(back[2].y_m, 1.0 / 3.0);
  EXPECT_EQ(back[2].heading_rad, -3.1);
  EXPECT_EQ(back[2].steps, 12);
  EXPECT_EQ(report.records, 3u);
}

TEST(TrajectoryCsv, Errors) {
  const auto error = [](const std::string& text) -> std::string {
    try {
      std::istringstream in(text);
      ReadTrajectoryCsv(in, "traj.csv");
    } catch (const ParseError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string header = std::string(kTrajectoryHeader) + "\n";
  EXPECT_EQ(error(""), "traj.csv: empty file");
  EXPECT_EQ(error("t_s,x_m\n"), "traj.csv:1: missing column 'y_m' in header");
  EXPECT_EQ(error(header + "0,0,0,0,-1,0\n"), "traj.csv:2: e_m: negative position error '-1'");
  EXPECT_EQ(error(header + "0,0,0,0,1,0\n0,nan,0,0,1,0\n"),
            "traj.csv:3: x_m: not a finite number: 'nan'");
  EXPECT_EQ(error(header + "0,0,0,0,1,2.5\n"),
            "traj.csv:2: steps: not a step count (integer >= 0): '2.5'");
}

TEST(StepEventsCsv, WriteThenRead) {
  const std::vector<StepEventRow> steps = {{0.62, 31}, {1.18, 59}};
  std::ostringstream out;
  WriteStepEventsCsv(out, steps);
  EXPECT_EQ(out.str(), "t_s,index\n0.62,31\n1.18,59\n");
  std::istringstream in(out.str());
  const auto back = ReadStepEventsCsv(in, "steps.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].t_s, 1.18);
  EXPECT_EQ(back[1].index, 59u);
  std::istringstream bad("t_s,index\n0.5,-1\n");
  EXPECT_THROW(ReadStepEventsCsv(bad, "steps.csv"), ParseError);
}

TEST(GeoJson, LocalMetres) {
  const std::vector<TrajectoryRow> trajectory = {{0, 0, 0, 0, 0, 0}, {1, 1.5, 2.0, 0, 0.1, 2}};
  Measurement m;
  m.t_s = 0.5;
  m.bssid = "00:11:22:33:44:55";
  m.ssid = "Net";
  m.rssi_dbm = -60;
  m.x_m = 0.7;
  m.y_m = 1.0;
  m.e_m = 0.05;
  TruthPoint truth{1.0, 1.4, 2.1, 4, true};
  const nlohmann::json doc = TrackToGeoJson(trajectory, {m}, {truth});
  EXPECT_EQ(doc["type"], "FeatureCollection");
  EXPECT_EQ(doc["apmap_coordinates"], "local-metres");
  ASSERT_EQ(doc["features"].size(), 3u);
  const auto& line = doc["features"][0];
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  EXPECT_EQ(line["geometry"]["coordinates"][1][0], 1.5);
  EXPECT_EQ(line["geometry"]["coordinates"][1][1], 2.0);
  EXPECT_EQ(line["properties"]["steps"], 2);
  const auto& point = doc["features"][1];
  EXPECT_EQ(point["geometry"]["type"], "Point");
  EXPECT_EQ(point["properties"]["kind"], "measurement");
  EXPECT_EQ(point["properties"]["bssid"], "00:11:22:33:44:55");
  EXPECT_EQ(point["geometry"]["coordinates"][0], 0.7);
  EXPECT_EQ(doc["features"][2]["properties"]["floor"], 4);
  std::ostringstream out;
  WriteGeoJson(out, doc);
  EXPECT_EQ(nlohmann::json::parse(out.str()), doc);
}

TEST(GeoJson, Wgs84WithOrigin) {
  GeoJsonOptions options;
  options.origin_lat_deg = 49.461316433032;
  options.origin_lon_deg = 11.110964442580;
  // 100 m north of the origin, then 100 m east of it: latitude grows by 100 / M, longitude by
  // 100 / (N cos φ) (WGS84 radii of curvature at the origin from a = 6378137 m,
  // f = 1/298.257223563); the tangent plane departs from the ellipsoid by x² / 2R ≈ 0.8 mm
  // over 100 m, hence tolerances of ~1.5 mm.
  const std::vector<TrajectoryRow> trajectory = {
      {0, 0, 0, 0, 0, 0}, {1, 0, 100, 0, 0, 0}, {2, 100, 0, 0, 0, 0}};
  const nlohmann::json doc = TrackToGeoJson(trajectory, {}, {}, options);
  EXPECT_EQ(doc["apmap_coordinates"], "wgs84");
  EXPECT_EQ(doc["apmap_origin"]["lat_deg"], 49.461316433032);
  const auto& coordinates = doc["features"][0]["geometry"]["coordinates"];
  EXPECT_NEAR(coordinates[0][0].get<double>(), 11.110964442580, 1e-12);  // longitude first
  EXPECT_NEAR(coordinates[0][1].get<double>(), 49.461316433032, 1e-12);
  const double phi = 49.461316433032 * M_PI / 180.0;
  const double e2 = (1.0 / 298.257223563) * (2.0 - 1.0 / 298.257223563);
  const double w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
  const double meridian = 6378137.0 * (1.0 - e2) / (w * std::sqrt(w));
  const double prime = 6378137.0 / std::sqrt(w);
  EXPECT_NEAR(coordinates[1][1].get<double>() - 49.461316433032, 100.0 / meridian * 180.0 / M_PI,
              1e-8);  // 1e-8 deg ≈ 1 mm
  EXPECT_NEAR(coordinates[1][0].get<double>(), 11.110964442580, 1e-12);
  EXPECT_NEAR(coordinates[2][0].get<double>() - 11.110964442580,
              100.0 / (prime * std::cos(phi)) * 180.0 / M_PI, 2e-8);
  EXPECT_NEAR(coordinates[2][1].get<double>(), 49.461316433032, 2e-8);
  options.origin_lat_deg = 95.0;
  EXPECT_THROW(TrackToGeoJson(trajectory, {}, {}, options), std::invalid_argument);
}

TEST(GeoJson, SinglePointTrajectoryAndBadUtf8) {
  Measurement m;
  m.bssid = "00:11:22:33:44:55";
  m.ssid = "\xff\xfe bad utf-8";
  const nlohmann::json doc = TrackToGeoJson({{0, 1, 2, 0, 0, 0}}, {m}, {});
  EXPECT_EQ(doc["features"][0]["geometry"]["type"], "Point");
  std::ostringstream out;
  EXPECT_NO_THROW(WriteGeoJson(out, doc));
  const nlohmann::json back = nlohmann::json::parse(out.str());
  EXPECT_NE(back["features"][1]["properties"]["ssid"].get<std::string>().find("bad utf-8"),
            std::string::npos);
}

}  // namespace
}  // namespace apmap::formats
