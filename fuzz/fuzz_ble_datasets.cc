// Fuzzes the UJI BLE and Kołakowski BLE converters (formats/datasets/ble_datasets.h). The input is
// split at '\x01' bytes into the converters' files: UJI rss, crd, tms, dep; Kołakowski df,
// anchors (the first two parts). Any input either converts or throws ParseError.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "apmap/formats/datasets/ble_datasets.h"
#include "apmap/formats/text/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts(4);
  std::size_t part = 0;
  for (char c : text) {
    if (c == '\x01' && part + 1 < parts.size()) {
      ++part;
    } else {
      parts[part] += c;
    }
  }
  try {
    std::istringstream rss(parts[0]), crd(parts[1]), tms(parts[2]), dep(parts[3]);
    apmap::formats::ParseUjiBle(rss, crd, parts[2].empty() ? nullptr : &tms, dep, "lib");
  } catch (const apmap::formats::ParseError&) {
  }
  try {
    std::istringstream df(parts[0]), anchors(parts[1]);
    apmap::formats::ParseKolakowskiBle(df, anchors, "fuzz");
  } catch (const apmap::formats::ParseError&) {
  }
  return 0;
}
