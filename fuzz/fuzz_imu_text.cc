// Fuzz target: the plain one-sample-per-line rate text of `apmap allan --rate`
// (formats/imu/imu_text.h) followed by the Allan deviation of whatever parsed. ParseError and
// invalid_argument (a log too short) are documented failures; anything else crashes.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "apmap/formats/imu/imu_text.h"
#include "apmap/formats/text/parse_error.h"
#include "apmap/imu/allan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto values = apmap::formats::ParseRateText(text, "fuzz");
    const auto ms = apmap::imu::AveragingFactors(apmap::imu::TauSpacing::kOctave,
                                                 apmap::imu::AllanStatistic::kOadev,
                                                 static_cast<std::int64_t>(values.size()));
    if (!ms.empty()) {
      apmap::imu::AllanOptions options;
      (void)apmap::imu::ComputeDeviationOfRate(values, 0.01, ms, options);
    }
  } catch (const apmap::formats::ParseError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
