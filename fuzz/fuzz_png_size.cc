// Fuzz target: the PNG header reader of the plots' background image (formats/plots/plot.h,
// PngSizeOfHeader). Never throws; a size it returns is within [1, 2^20] on both axes.
#include <cstddef>
#include <cstdint>
#include <span>

#include "apmap/formats/plots/plot.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto pixels = apmap::formats::PngSizeOfHeader(std::span<const unsigned char>(data, size));
  if (pixels && (pixels->first < 1 || pixels->second < 1 || pixels->first > (1 << 20) ||
                 pixels->second > (1 << 20))) {
    apmap::fuzz::Violated("size out of range");
  }
  return 0;
}
