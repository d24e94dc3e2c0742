// Fuzzes the truth-file and aps.csv readers (formats/ap_files.h): any input either parses or
// throws ParseError; anything else (crash, other exception, sanitizer report) is a bug. What
// parses also becomes an AP map (formats/ap_map_file.h), which must be constructible, and a
// scan of its first BSSIDs is positioned (position::LocateScan never throws for a valid map).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "apmap/formats/ap_files.h"
#include "apmap/formats/ap_map_file.h"
#include "apmap/formats/parse_error.h"
#include "apmap/position/scan_locator.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(text);
    const auto truth = apmap::formats::ReadApTruth(in, "fuzz");
    std::ostringstream out;
    apmap::formats::WriteApTruth(out, truth);
    std::istringstream back(out.str());
    if (apmap::formats::ReadApTruth(back, "round-trip").size() != truth.size()) __builtin_trap();
  } catch (const apmap::formats::ParseError&) {
  }
  try {
    std::istringstream in(text);
    const auto records = apmap::formats::ReadApEstimates(in, "fuzz");
    std::ostringstream out;
    apmap::formats::WriteApEstimates(out, records);
    std::istringstream back(out.str());
    if (apmap::formats::ReadApEstimates(back, "round-trip").size() != records.size()) {
      __builtin_trap();
    }
    const auto rows = apmap::formats::ApMapRows(records);
    if (!rows.empty()) {
      const apmap::position::ApMap map(rows);
      apmap::position::Scan scan;
      for (std::size_t k = 0; k < map.size() && k < 8; ++k) {
        scan.observations.push_back({map.bssid(k), "", -40.0 - 5.0 * static_cast<double>(k)});
      }
      const apmap::position::Fix fix = apmap::position::LocateScan(map, scan);
      if (!fix.ok || !std::isfinite(fix.x_m) || !std::isfinite(fix.r95_m)) __builtin_trap();
    }
  } catch (const apmap::formats::ParseError&) {
  }
  return 0;
}
