// Fuzz target: the `--origin LAT,LON[,H]` parser (formats/text/geodetic_origin_text.h). It never
// throws; an accepted origin lies in the documented ranges, a refusal has a short printable
// message.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "apmap/formats/text/geodetic_origin_text.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const apmap::formats::GeodeticOriginParse p = apmap::formats::ParseGeodeticOrigin(text);
  if (p.origin) {
    if (!p.error.empty()) apmap::fuzz::Violated("an origin with an error");
    const auto& o = *p.origin;
    if (!(o.latitude_deg >= -90.0 && o.latitude_deg <= 90.0)) apmap::fuzz::Violated("latitude");
    if (!(o.longitude_deg >= -180.0 && o.longitude_deg <= 180.0)) {
      apmap::fuzz::Violated("longitude");
    }
    if (!(o.height_m >= -11000.0 && o.height_m <= 100000.0)) apmap::fuzz::Violated("height");
    return 0;
  }
  if (p.error.empty() || p.error.size() > 120) apmap::fuzz::Violated("error message length");
  for (const char c : p.error) {
    if (c < 0x20 || c > 0x7e) apmap::fuzz::Violated("unprintable byte in the message");
  }
  return 0;
}
