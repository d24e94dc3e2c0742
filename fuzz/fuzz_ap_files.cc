// Fuzzes the truth-file and aps.csv readers (formats/ap_files.h): any input either parses or
// throws ParseError; anything else (crash, other exception, sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "apmap/formats/ap_files.h"
#include "apmap/formats/parse_error.h"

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
  } catch (const apmap::formats::ParseError&) {
  }
  return 0;
}
