// libFuzzer target: a measurement file on arbitrary bytes through the whole of `apmap locate`
// (formats::ReadMeasurements -> locate::LocateAccessPoints) with the default method, the thesis
// grid and negative information, on one thread and small grid limits so an input spread over
// 10^300 m is a reported "grid too large", not an hour-long run. A ParseError is the documented
// failure of the reader; LocateAccessPoints must then return one result per located BSSID with
// either a finite position or none, never a crash, NaN position or an exception.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "apmap/formats/track/measurement_file.h"
#include "apmap/locate/ap_locator.h"
#include "fuzz_common.h"

namespace {

constexpr std::size_t kMaxMeasurements = 400;  // keeps one input well under a second

void CheckSummary(const apmap::locate::LocateSummary& summary, std::size_t measurements) {
  if (summary.measurements_in != measurements) apmap::fuzz::Violated("measurement count lost");
  std::set<std::string> seen;
  for (const auto& ap : summary.aps) {
    if (!seen.insert(ap.bssid + "/" + std::to_string(ap.floor)).second) {
      apmap::fuzz::Violated("one BSSID and floor reported twice");
    }
    if (ap.has_position && !(std::isfinite(ap.x_m) && std::isfinite(ap.y_m))) {
      apmap::fuzz::Violated("a position that is not finite");
    }
    if (ap.n_meas > measurements) apmap::fuzz::Violated("more measurements used than given");
    if (std::isfinite(ap.area95_m2) && ap.area95_m2 < 0.0) apmap::fuzz::Violated("negative area");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto read = apmap::fuzz::ReadMeasurementsOrNothing(data, size);
  if (!read) return 0;
  std::vector<apmap::Measurement>& measurements = *read;
  if (measurements.size() > kMaxMeasurements) measurements.resize(kMaxMeasurements);

  apmap::locate::LocateSettings settings;
  settings.threads = 1;
  settings.grid.max_cells = 200'000;
  settings.joint.max_cells = 2'500;
  settings.max_misses = 20;
  settings.field.max_coarse_cells = 400;
  for (const auto method : {apmap::locate::Method::kField, apmap::locate::Method::kJoint,
                            apmap::locate::Method::kThesis}) {
    settings.method = method;
    settings.joint.negative_information = method == apmap::locate::Method::kJoint;
    CheckSummary(apmap::locate::LocateAccessPoints(measurements, settings), measurements.size());
  }
  return 0;
}
