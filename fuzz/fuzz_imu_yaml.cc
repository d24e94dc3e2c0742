// Fuzz target: the imu.yaml reader (formats/imu/imu_yaml.h) and a write/read round trip.
// ParseError is the documented failure; anything else crashes.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "apmap/formats/imu/imu_yaml.h"
#include "apmap/formats/text/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const apmap::formats::ImuYaml yaml = apmap::formats::ParseImuYaml(in, "fuzz");
    std::ostringstream out;
    apmap::formats::WriteImuYaml(out, yaml);
    std::istringstream again(out.str());
    (void)apmap::formats::ParseImuYaml(again, "fuzz-roundtrip");
  } catch (const apmap::formats::ParseError&) {
  }
  return 0;
}
