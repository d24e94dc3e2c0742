// libFuzzer target: apmap::formats::ReadMeasurements on arbitrary bytes, and the round trip
// WriteMeasurements -> ReadMeasurements of whatever it accepted, which must give the same
// measurements (CSV quoting of any SSID/device text included; CR/LF are documented to become
// spaces). A ParseError on the input is the documented failure; anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "apmap/formats/track/measurement_file.h"
#include "fuzz_common.h"

namespace {
std::string WithoutLineBreaks(std::string text) {
  for (char& c : text) {
    if (c == '\r' || c == '\n') c = ' ';
  }
  return text;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto read = apmap::fuzz::ReadMeasurementsOrNothing(data, size);
  if (!read) return 0;
  std::vector<apmap::Measurement>& measurements = *read;
  for (const auto& m : measurements) {
    if (!(m.e_m >= 0.0) || !std::isfinite(m.x_m) || m.bssid.size() != 17) {
      apmap::fuzz::Violated("accepted an invalid measurement");
    }
  }
  std::stringstream text;
  apmap::formats::WriteMeasurements(text, measurements);
  const auto back = apmap::formats::ReadMeasurements(text, "round-trip.csv");
  if (back.size() != measurements.size()) apmap::fuzz::Violated("round trip changed the count");
  for (std::size_t i = 0; i < back.size(); ++i) {
    const auto& a = measurements[i];
    const auto& b = back[i];
    if (a.t_s != b.t_s || a.bssid != b.bssid || WithoutLineBreaks(a.ssid) != b.ssid ||
        a.freq_mhz != b.freq_mhz || a.rssi_dbm != b.rssi_dbm || a.x_m != b.x_m || a.y_m != b.y_m ||
        a.e_m != b.e_m || a.has_floor != b.has_floor || a.floor != b.floor ||
        WithoutLineBreaks(a.device) != b.device) {
      apmap::fuzz::Violated("round trip changed a measurement");
    }
  }
  return 0;
}
