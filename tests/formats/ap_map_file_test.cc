// The AP map read from aps.csv, and scans grouped from a measurement file.
#include "apmap/formats/ap_map_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "apmap/formats/scan_file.h"

namespace apmap::formats {
namespace {

// Positioned rows become the map (fitted C, n kept), position-less ones are skipped and counted;
// an aps.csv written before c_dbm/n existed reads with them unknown.
TEST(ApMapFile, RowsWithAPositionWithTheirFits) {
  std::istringstream in(
      "bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags,c_dbm,n\n"
      "00:00:00:00:00:01,a,4,10,20,field,,50,4,30,,-41.5,2.75\n"
      "00:00:00:00:00:02,b,,,,,,,,1,no_estimate,,\n"
      "00:00:00:00:00:03,c,4,12,22,centroid10,,,0,3,fallback,,\n"
      "00:00:00:00:00:04,d,4,1e6,22,field,,,3,3,,,\n");
  ParseReport report;
  const auto rows = ApMapRows(ReadApEstimates(in, "aps.csv"), &report);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(report.skipped.at("no position"), 1u);
  EXPECT_EQ(report.skipped.at("r95_m not positive"), 1u);
  EXPECT_EQ(report.skipped.at("position beyond 100 km"), 1u);
  EXPECT_DOUBLE_EQ(rows[0].c_dbm, -41.5);
  EXPECT_DOUBLE_EQ(rows[0].n, 2.75);
  EXPECT_DOUBLE_EQ(rows[0].r95_m, 4.0);
  EXPECT_TRUE(rows[0].has_floor);
  EXPECT_EQ(rows[0].floor, 4);
  EXPECT_TRUE(std::isnan(rows[1].c_dbm));
  EXPECT_TRUE(std::isnan(rows[1].r95_m));

  std::istringstream old(
      "bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags\n"
      "00:00:00:00:00:01,a,,1,2,joint,,,3,9,\n");
  const auto old_rows = ApMapRows(ReadApEstimates(old, "old.csv"));
  ASSERT_EQ(old_rows.size(), 1u);
  EXPECT_TRUE(std::isnan(old_rows[0].n));
}

TEST(ApMapFile, AFileWithoutPositionsIsAnError) {
  const auto path = std::filesystem::temp_directory_path() / "apmap_no_positions_aps.csv";
  {
    std::ofstream out(path);
    out << "bssid,x_m,y_m\n00:00:00:00:00:01,,\n";
  }
  EXPECT_THROW(ReadApMap(path), ParseError);
  std::filesystem::remove(path);
}

TEST(ScanFile, GroupsTheRowsOfOneScan) {
  const auto path = std::filesystem::temp_directory_path() / "apmap_scan_file_meas.csv";
  {
    std::ofstream out(path);
    out << "t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device\n"
           "10.5,00:00:00:00:00:01,,2412,-50,1,2,0.5,,p\n"
           "10.5,00:00:00:00:00:02,,2412,-60,1,2,0.5,,p\n"
           "12,00:00:00:00:00:01,,2412,-55,3,2,0.6,,p\n";
  }
  const auto scans = ReadScans(path);
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[0].scan.observations.size(), 2u);
  EXPECT_DOUBLE_EQ(scans[1].x_m, 3.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace apmap::formats
