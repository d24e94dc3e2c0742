// Shared pieces of the formats fuzz targets: the input as a stream, and invariant checks that
// abort (so libFuzzer reports them) when a reader returns something its documentation rules out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apmap/formats/logs/sensor_log.h"
#include "apmap/formats/track/measurement_file.h"

// The libFuzzer entry point each target defines (declared for -Wmissing-declarations).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace apmap::fuzz {

inline std::istringstream InputStream(const std::uint8_t* data, std::size_t size) {
  return std::istringstream(std::string(reinterpret_cast<const char*>(data), size));
}

// The measurement file in the input, or nothing when the reader reports a ParseError (its
// documented failure).
inline std::optional<std::vector<Measurement>> ReadMeasurementsOrNothing(const std::uint8_t* data,
                                                                         std::size_t size) {
  auto in = InputStream(data, size);
  try {
    return formats::ReadMeasurements(in, "fuzz.csv");
  } catch (const formats::ParseError&) {
    return std::nullopt;
  }
}

[[noreturn]] inline void Violated(const char* what) {
  std::fprintf(stderr, "invariant violated: %s\n", what);
  std::abort();
}

template <typename Stream>
void CheckStrictlyIncreasing(const Stream& stream, const char* what) {
  for (std::size_t i = 1; i < stream.size(); ++i) {
    if (!(stream[i].t_s > stream[i - 1].t_s)) Violated(what);
  }
}

// Time order policy and value sanity of any SensorLog (sensor_log.h).
inline void CheckSensorLog(const formats::SensorLog& log) {
  if (log.SampleCount() == 0) Violated("a log without samples was returned");
  CheckStrictlyIncreasing(log.accel, "accel time order");
  CheckStrictlyIncreasing(log.gyro, "gyro time order");
  CheckStrictlyIncreasing(log.mag, "mag time order");
  CheckStrictlyIncreasing(log.rotation_vector, "rotation vector time order");
  CheckStrictlyIncreasing(log.wifi, "wifi time order");
  CheckStrictlyIncreasing(log.truth, "truth time order");
  CheckStrictlyIncreasing(log.step_truth, "step truth time order");
  for (const auto& scan : log.wifi) {
    if (scan.observations.empty()) Violated("empty wifi scan");
    for (const auto& o : scan.observations) {
      if (o.bssid.size() != 17) Violated("bssid not normalised");
    }
  }
  for (const auto& s : log.accel) {
    if (!s.value.allFinite()) Violated("non-finite accel");
  }
}

}  // namespace apmap::fuzz
