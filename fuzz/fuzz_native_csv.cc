// libFuzzer target: apmap::formats::ReadNativeCsv on arbitrary bytes, and the round trip
// WriteNativeCsv -> ReadNativeCsv of whatever it accepted, which must give the same samples.
// A ParseError on the input is the documented failure; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "apmap/formats/logs/native_csv.h"
#include "fuzz_common.h"

namespace {
void CheckSame(const std::vector<apmap::Vec3Sample>& a, const std::vector<apmap::Vec3Sample>& b) {
  if (a.size() != b.size()) apmap::fuzz::Violated("round trip changed a sample count");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].t_s != b[i].t_s || a[i].value != b[i].value) {
      apmap::fuzz::Violated("round trip changed a sample");
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = apmap::fuzz::InputStream(data, size);
  apmap::formats::SensorLog log;
  try {
    log = apmap::formats::ReadNativeCsv(in, "fuzz.csv");
  } catch (const apmap::formats::ParseError&) {
    return 0;
  }
  apmap::fuzz::CheckSensorLog(log);
  std::stringstream text;
  apmap::formats::WriteNativeCsv(text, log);
  const apmap::formats::SensorLog back = apmap::formats::ReadNativeCsv(text, "round-trip.csv");
  CheckSame(log.accel, back.accel);
  CheckSame(log.gyro, back.gyro);
  CheckSame(log.mag, back.mag);
  return 0;
}
