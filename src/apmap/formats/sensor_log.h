// A phone log in memory, whatever file format it came from (MS ILC 2.0 path file, IPIN
// GetSensorData logfile, Oxford step-counter CSV, native `t_s,sensor,x,y,z` CSV).
// See docs/formats.md for each format, what is skipped, and how time order is handled.
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/formats/parse_error.h"

namespace apmap::formats {

enum class LogFormat { kMsIlc, kIpin, kOxfordSteps, kNativeCsv };

struct SensorLog {
  std::string source;                  // file path as given
  LogFormat format = LogFormat::kNativeCsv;
  // Unix epoch (s) of t_s = 0, NaN when the log has no absolute time.
  double t0_unix_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3Sample> accel;       // m/s², body frame, time order
  std::vector<Vec3Sample> gyro;        // rad/s
  std::vector<Vec3Sample> mag;         // µT
  std::vector<WifiScan> wifi;          // scans in time order
  std::vector<TruthPoint> truth;       // ground-truth positions (local metres)
  std::vector<StepCountTruth> step_truth;  // cumulative step counts (Oxford)
  std::map<std::string, std::string> metadata;  // e.g. "phone" -> "OPPO PBCM10", "floor"
  ParseReport report;

  bool HasAbsoluteTime() const { return !std::isnan(t0_unix_s); }
};

std::string ToString(LogFormat format);

}  // namespace apmap::formats
