// The input of `apmap allan`: one IMU sensor's rate samples, per axis, with the sampling
// period they are treated as uniform at (thesis §3.2.1, §4.2.1).
//
// The file is either a phone log (any format of log_reader.h, recognised from its first
// non-blank line by DetectLogFormat) or the plain one-sample-per-line text of imu_text.h:
//   phone log   the gyroscope (rad/s) or accelerometer (m/s²) stream, x, y, z or one axis;
//               τ0 = the stream's mean sampling period (event-based samples treated as uniform,
//               §4.2.1) unless a rate is given. A stream in which the reader dropped samples
//               because time went backwards or repeated ("out-of-order <sensor>",
//               "duplicate-time <sensor>", sensor_log.h) is refused: its intervals would be
//               wrong.
//   plain text  one series (named after the requested axis, "x" for all); τ0 = 1/rate, and
//               the rate is required.
// Fewer than 3 samples is refused. Every refusal is a ParseError naming the file.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apmap/imu/sampling.h"

namespace apmap::formats {

enum class RateSensor { kGyroscope, kAccelerometer };

// "gyro" / "accel", the names used in log reports and messages.
const char* ToString(RateSensor sensor);

struct RateInputOptions {
  RateSensor sensor = RateSensor::kGyroscope;
  std::optional<int> axis;  // 0, 1, 2 = x, y, z; nullopt: all three (a phone log)
  double rate_hz = 0.0;     // > 0: τ0 = 1/rate_hz (overrides a log's mean rate); 0: none given
};

struct RateInput {
  std::vector<std::vector<double>> axes;  // 1 (plain text or one axis) or 3 (x, y, z)
  std::vector<std::string> axis_names;    // "x", "y", "z"
  double tau0_s = 0.0;                    // sampling period used, s
  imu::SamplingStats sampling;            // of the log's timestamps, or uniform at the rate
  bool from_log = false;                  // a phone log (false: plain text)
};

// Reads path as described above. progress, when set, is called with the fraction of a plain
// text file read (0…1).
RateInput ReadRateInput(const std::filesystem::path& path, const RateInputOptions& options,
                        const std::function<void(double)>& progress = {});

// Whether path's first non-blank line (a UTF-8 byte-order mark ignored) is that of a phone
// log format; false for an empty file. ParseError when it cannot be opened.
bool IsPhoneLog(const std::filesystem::path& path);

}  // namespace apmap::formats
