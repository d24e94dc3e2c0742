// IPIN competition logfiles as written by the GetSensorData Android app (IPIN 2016-2023 tracks
// "smartphone based"): `;`-separated text, one record a line, `%` comment lines, the first
// field a four-letter record tag:
//
//   ACCE;AppTimestamp(s);SensorTimestamp(s);Acc_X(m/s²);Acc_Y;Acc_Z;Accuracy
//   GYRO;AppTimestamp(s);SensorTimestamp(s);Gyr_X(rad/s);Gyr_Y;Gyr_Z;Accuracy
//   MAGN;AppTimestamp(s);SensorTimestamp(s);Mag_X(µT);Mag_Y;Mag_Z;Accuracy
//   WIFI;AppTimestamp(s);SensorTimestamp(s);Name_SSID;MAC_BSSID;Frequency(MHz);RSS(dBm)
//   POSI;Timestamp(s);Counter;Latitude(deg);Longitude(deg);floor ID;Building ID
//
// t_s = AppTimestamp, the one clock that every record (sensors, WiFi, POSI ground truth) shares
// (SensorTimestamp is per sensor, and POSI has none). Consecutive WIFI rows with the same
// AppTimestamp are one scan (the app writes a scan's results in one burst with one app time).
// POSI latitude/longitude become local east/north metres about an origin (the first POSI point
// unless IpinOptions gives one) with GeographicLib::LocalCartesian; the origin is recorded in
// metadata "origin_lat_deg"/"origin_lon_deg". Every other tag (PRES, AHRS, BLE4, GNSS, LIGH,
// PROX, SOUN, RFID, IMUX, IMUL, ...) is counted under its tag in report.skipped. The log has no
// Unix time (t0_unix_s is NaN). Details and the error policy: docs/formats.md.
#pragma once

#include <filesystem>
#include <istream>
#include <limits>
#include <string>

#include "apmap/formats/logs/sensor_log.h"

namespace apmap::formats {

struct IpinOptions {
  // Origin of the local east/north frame of the POSI ground truth, WGS84 degrees (latitude in
  // [-90, 90], longitude in [-180, 180]); NaN (default) = the first POSI point of the log.
  // Give it when several logs of one building must share a frame.
  double origin_lat_deg = std::numeric_limits<double>::quiet_NaN();
  double origin_lon_deg = std::numeric_limits<double>::quiet_NaN();
};

// Throws std::invalid_argument for an origin out of range (or only one of the two given).
SensorLog ReadIpin(std::istream& in, const std::string& name, const IpinOptions& options = {});
SensorLog ReadIpin(const std::filesystem::path& path, const IpinOptions& options = {});

}  // namespace apmap::formats
