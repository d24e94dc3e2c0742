// libFuzzer target: apmap::formats::ReadOxfordSteps on arbitrary bytes. A ParseError is the
// documented failure; any other exception, a crash or a broken SensorLog invariant is a bug.
#include <cstddef>
#include <cstdint>

#include "apmap/formats/logs/oxford_steps.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = apmap::fuzz::InputStream(data, size);
  try {
    apmap::fuzz::CheckSensorLog(apmap::formats::ReadOxfordSteps(in, "fuzz.csv"));
  } catch (const apmap::formats::ParseError&) {
  }
  return 0;
}
