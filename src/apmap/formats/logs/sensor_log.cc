#include "apmap/formats/logs/sensor_log.h"

namespace apmap::formats {

std::string ToString(LogFormat format) {
  switch (format) {
    case LogFormat::kMsIlc:
      return "ms-ilc";
    case LogFormat::kIpin:
      return "ipin";
    case LogFormat::kOxfordSteps:
      return "oxford-steps";
    case LogFormat::kNativeCsv:
      return "native-csv";
  }
  return "unknown";
}

namespace detail {

void RequireSamples(const SensorLog& log) {
  if (log.SampleCount() > 0) return;
  std::string reason = "no sensor samples or WiFi scans in this " + ToString(log.format) + " log";
  if (log.report.SkippedTotal() > 0) {
    reason += " (skipped:";
    for (const auto& [what, count] : log.report.skipped) {
      reason += " " + what + "=" + std::to_string(count);
    }
    reason += ")";
  }
  throw ParseError(log.source, 0, reason);
}

}  // namespace detail
}  // namespace apmap::formats
