// libFuzzer target: apmap::formats::ReadSensorLog on arbitrary bytes. A ParseError is the
// documented failure; any other exception, a crash or a broken SensorLog invariant is a bug.
#include <cstddef>
#include <cstdint>

#include "apmap/formats/logs/log_reader.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = apmap::fuzz::InputStream(data, size);
  try {
    apmap::fuzz::CheckSensorLog(apmap::formats::ReadSensorLog(in, "fuzz.log"));
  } catch (const apmap::formats::ParseError&) {
  }
  return 0;
}
