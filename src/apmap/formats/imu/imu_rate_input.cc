#include "apmap/formats/imu/imu_rate_input.h"

#include <fmt/format.h>

#include <fstream>
#include <string>

#include "apmap/formats/imu/imu_text.h"
#include "apmap/formats/logs/log_reader.h"
#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/parse_error.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

// The reader's count of samples dropped for time order in this sensor's stream (sensor_log.h
// names them "duplicate-time <stream>" and "out-of-order <stream>").
void RequireTimeOrder(const ParseReport& report, const std::string& name, RateSensor sensor) {
  const std::string stream = ToString(sensor);
  for (const char* kind : {"duplicate-time ", "out-of-order "}) {
    const auto it = report.skipped.find(kind + stream);
    if (it == report.skipped.end()) continue;
    throw ParseError(name, 0,
                     fmt::format("time goes backwards or repeats in the {} stream ({} samples: {})",
                                 stream, it->second, it->first));
  }
}

RateInput FromLog(const std::filesystem::path& path, const RateInputOptions& options) {
  const std::string name = path.string();
  const SensorLog log = ReadSensorLog(path);
  const std::vector<Vec3Sample>& samples =
      options.sensor == RateSensor::kGyroscope ? log.gyro : log.accel;
  RequireTimeOrder(log.report, name, options.sensor);
  if (samples.size() < 3) {
    throw ParseError(name, 0,
                     fmt::format("only {} {} samples (need at least 3)", samples.size(),
                                 ToString(options.sensor)));
  }
  RateInput in;
  std::vector<double> t(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) t[k] = samples[k].t_s;
  in.sampling = imu::ComputeSamplingStats(t);
  if (!in.sampling.usable) throw ParseError(name, 0, "timestamps do not increase");
  in.tau0_s = options.rate_hz > 0.0 ? 1.0 / options.rate_hz : in.sampling.mean_period_s;
  in.from_log = true;
  for (int a = 0; a < 3; ++a) {
    if (options.axis && *options.axis != a) continue;
    std::vector<double> y(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) y[k] = samples[k].value[a];
    in.axes.push_back(std::move(y));
    in.axis_names.emplace_back(1, "xyz"[a]);
  }
  return in;
}

RateInput FromText(const std::filesystem::path& path, const RateInputOptions& options,
                   const std::function<void(double)>& progress) {
  const std::string name = path.string();
  if (!(options.rate_hz > 0.0)) {
    throw ParseError(name, 0,
                     "not a phone log (MS ILC, IPIN, Oxford or native t_s,sensor,x,y,z CSV); "
                     "for a plain text file of one sample per line give --rate HZ");
  }
  RateInput in;
  in.axes.push_back(ReadRateText(path, progress));
  in.axis_names.emplace_back(1, "xyz"[options.axis.value_or(0)]);
  in.tau0_s = 1.0 / options.rate_hz;
  in.sampling.samples = in.axes[0].size();
  in.sampling.mean_period_s = in.tau0_s;
  in.sampling.mean_rate_hz = options.rate_hz;
  in.sampling.duration_s = in.tau0_s * static_cast<double>(in.axes[0].size());
  in.sampling.usable = true;
  if (in.axes[0].size() < 3) {
    throw ParseError(name, 0, fmt::format("only {} samples (need at least 3)", in.axes[0].size()));
  }
  return in;
}

}  // namespace

const char* ToString(RateSensor sensor) {
  return sensor == RateSensor::kGyroscope ? "gyro" : "accel";
}

bool IsPhoneLog(const std::filesystem::path& path) {
  std::ifstream probe = OpenForReading(path);
  std::string line;
  bool first = true;
  while (std::getline(probe, line)) {
    if (first && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
    first = false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    return DetectLogFormat(line).has_value();
  }
  return false;
}

RateInput ReadRateInput(const std::filesystem::path& path, const RateInputOptions& options,
                        const std::function<void(double)>& progress) {
  return IsPhoneLog(path) ? FromLog(path, options) : FromText(path, options, progress);
}

}  // namespace apmap::formats
