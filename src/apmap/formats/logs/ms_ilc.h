// Microsoft Indoor Location Competition 2.0 path files (github.com/location-competition/
// indoor-location-competition-20, README "Trace File Format"): tab-separated text, one record a
// line, `#` header lines, the first field a Unix time in ms, the second the record type:
//
//   #	startTime:1574155836828
//   #	Brand:OPPO	Model:PBCM10	AndroidName:8.1.0	APILevel:27
//   1574155836837	TYPE_WAYPOINT	194.5006	132.44722
//   1574155836960	TYPE_ACCELEROMETER	-0.54826355	-1.2245789	6.793915	2
//   1574155838741	TYPE_WIFI	JOY CITY	04:40:a9:a1:89:c0	-49	5745
//   1574155837972
//
// Kept: TYPE_ACCELEROMETER (m/s²), TYPE_GYROSCOPE (rad/s), TYPE_MAGNETIC_FIELD (µT),
// TYPE_ROTATION_VECTOR (x, y, z of Android's rotation vector), TYPE_WIFI (ssid, bssid, rssi dBm,
// frequency MHz, last-seen ms; rows with the same record time form one WifiScan), TYPE_WAYPOINT
// (x, y in metres in the floor-plan frame -> truth). Every other type (the *_UNCALIBRATED
// sensors, TYPE_BEACON / TYPE_BLUE / TYPE_BLU4 Bluetooth rows, TYPE_DIST1/2,
// TYPE_SENSOR_MAGNETIC_FIELD_ACCURACY_CHANGED, anything unknown) is counted under its type name
// in report.skipped. t_s = (ms − first record's ms) / 1000 and t0_unix_s = first ms / 1000.
// Header metadata: "phone" (Brand Model), "floor" (FloorName), "site" (SiteName),
// "start_unix_ms"/"end_unix_ms", plus every raw header key as "msilc.<key>" and the sensor
// description lines as "msilc.sensor.<android type>.<key>". Details, quirks and the error
// policy: docs/formats.md.
#pragma once

#include <filesystem>
#include <istream>
#include <string>

#include "apmap/formats/logs/sensor_log.h"

namespace apmap::formats {

SensorLog ReadMsIlc(std::istream& in, const std::string& name);
SensorLog ReadMsIlc(const std::filesystem::path& path);

// Floor number from an MS ILC floor name: "F4" / "4F" -> 4, "B1" / "1B" -> -1; false otherwise.
bool ParseMsIlcFloorName(std::string_view floor_name, int& floor);

}  // namespace apmap::formats
