// A phone log in memory, whatever file format it came from (MS ILC 2.0 path file, IPIN
// GetSensorData logfile, Oxford step-counter CSV, native `t_s,sensor,x,y,z` CSV).
// See docs/formats.md for each format, what is skipped, and how time order is handled.
//
// Time order policy (every reader): each sensor stream (accel, gyro, mag, rotation vector, WiFi
// scans, truth, step counts) is kept in strictly increasing time. A sample older than the last
// accepted sample of its stream is dropped and counted as "out-of-order <stream>"; a sample with
// exactly the same time is dropped and counted as "duplicate-time <stream>". Nothing is
// reordered. Streams are independent: a WiFi row may be older than the last accelerometer row.
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/no_value.h"
#include "apmap/core/samples.h"
#include "apmap/core/sensor_limits.h"
#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {

enum class LogFormat { kMsIlc, kIpin, kOxfordSteps, kNativeCsv };

struct SensorLog {
  std::string source;  // file path (or stream name) as given
  LogFormat format = LogFormat::kNativeCsv;
  // Unix epoch (s) of t_s = 0, NaN when the log has no absolute time.
  double t0_unix_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3Sample> accel;  // m/s², body frame, time order
  std::vector<Vec3Sample> gyro;   // rad/s
  std::vector<Vec3Sample> mag;    // µT
  // Android TYPE_ROTATION_VECTOR values[0..2] = axis · sin(θ/2) of the rotation from the body
  // frame to the world frame (east, north, up); unitless, |value| ≤ 1. The scalar part is
  // w = sqrt(1 − |value|²). Only MS ILC logs carry it; a reference attitude for tests (on the
  // fixture walk it turns mean accel into (0.00, 0.08, 10.05) m/s², see ms_ilc_test.cc).
  std::vector<Vec3Sample> rotation_vector;
  std::vector<WifiScan> wifi;              // scans in time order
  std::vector<TruthPoint> truth;           // ground-truth positions (local metres)
  std::vector<StepCountTruth> step_truth;  // cumulative step counts (Oxford)
  // WGS84 latitude/longitude of the local frame's origin (x = y = 0) when the log is
  // geo-referenced (IPIN: its first POSI record, or the reader's option), kNoValue otherwise.
  // Typed, not a metadata string, so no caller re-parses it.
  double origin_lat_deg = kNoValue, origin_lon_deg = kNoValue;
  // Free-form descriptions, e.g. "phone" -> "OPPO PBCM10", "floor" -> "F4" (docs/formats.md);
  // shown, never parsed back.
  std::map<std::string, std::string> metadata;
  ParseReport report;

  bool HasAbsoluteTime() const { return !std::isnan(t0_unix_s); }
  bool HasOrigin() const { return HasValue(origin_lat_deg) && HasValue(origin_lon_deg); }
  // Total number of sensor samples and WiFi scans (what "a log with no samples" means).
  std::size_t SampleCount() const {
    return accel.size() + gyro.size() + mag.size() + rotation_vector.size() + wifi.size();
  }
};

// "ms-ilc", "ipin", "oxford-steps", "native-csv" (the names used in messages and the CLI).
std::string ToString(LogFormat format);

namespace detail {

// The time order policy above for one stream, shared by every reader. stream_name is the
// stream's name in the report ("accel", "gyro", "mag", "rotation-vector", "wifi", "truth",
// "steps"). Returns true when the sample at t_s may be appended: its time is later than last,
// and not more than kMaxTimeJumpS later (core/sensor_limits.h: one corrupt +10 y time stamp
// is dropped, instead of being kept and making every later sample "out of order").
inline bool AcceptInTimeOrder(double t_s, double last_t_s, bool has_last,
                              std::string_view stream_name, ParseReport& report,
                              const std::string& file, std::size_t line) {
  if (!has_last || (t_s > last_t_s && t_s - last_t_s <= kMaxTimeJumpS)) return true;
  const bool duplicate = t_s == last_t_s;
  std::string what = t_s > last_t_s ? "time-jump "
                     : duplicate    ? "duplicate-time "
                                    : "out-of-order ";
  what += stream_name;
  report.Skip(what);
  report.Warn(file, line, what + " sample dropped");
  return false;
}

template <typename Sample>
bool AppendInTimeOrder(std::vector<Sample>& stream, const Sample& sample,
                       std::string_view stream_name, ParseReport& report, const std::string& file,
                       std::size_t line) {
  const bool has_last = !stream.empty();
  if (!AcceptInTimeOrder(sample.t_s, has_last ? stream.back().t_s : 0.0, has_last, stream_name,
                         report, file, line)) {
    return false;
  }
  stream.push_back(sample);
  return true;
}

// Throws ParseError (line 0) when log holds no sensor samples and no WiFi scans.
void RequireSamples(const SensorLog& log);

}  // namespace detail
}  // namespace apmap::formats
