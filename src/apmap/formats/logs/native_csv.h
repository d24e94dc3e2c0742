// The native sensor CSV: apmap's own plain format for IMU samples, one sample a row,
//
//   t_s,sensor,x,y,z
//   0.000,accel,-0.548,-1.225,6.794
//   0.000,gyro,0.577,-0.161,-0.270
//
// header exactly `t_s,sensor,x,y,z`; t_s in seconds since the start of the log; sensor is
// `accel` (specific force, m/s²), `gyro` (angular rate, rad/s) or `mag` (flux density, µT), all in
// the body frame (core/samples.h). Rows are in time order; the time order policy of
// sensor_log.h applies per sensor. An unknown sensor name is skipped and counted as
// "unknown sensor <name>". A bad number or a row with the wrong field count is a ParseError
// (file:line). The log has no absolute time (t0_unix_s is NaN). See docs/formats.md.
#pragma once

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>

#include "apmap/formats/logs/sensor_log.h"

namespace apmap::formats {

inline constexpr std::string_view kNativeCsvHeader = "t_s,sensor,x,y,z";

// Reads a native sensor CSV; name is used in messages and as SensorLog::source.
SensorLog ReadNativeCsv(std::istream& in, const std::string& name);
SensorLog ReadNativeCsv(const std::filesystem::path& path);

// Writes accel, gyro and mag of log merged in time order (at equal times accel, then gyro, then
// mag), numbers in shortest round-trip form, so ReadNativeCsv(WriteNativeCsv(log)) == log.
void WriteNativeCsv(std::ostream& out, const SensorLog& log);
void WriteNativeCsv(const std::filesystem::path& path, const SensorLog& log);

}  // namespace apmap::formats
