#include "apmap/core/resampler.h"

#include <string>

namespace apmap {

void ValidateResamplerSettings(const ResamplerSettings& settings) {
  if (!(settings.rate_hz > 0.0 && settings.rate_hz <= 1e6)) {
    throw std::invalid_argument("ResamplerSettings.rate_hz must be in (0, 1e6], got " +
                                std::to_string(settings.rate_hz));
  }
  if (!(settings.max_gap_s > 0.0 && settings.max_gap_s <= 3600.0)) {
    throw std::invalid_argument("ResamplerSettings.max_gap_s must be in (0, 3600], got " +
                                std::to_string(settings.max_gap_s));
  }
  if (settings.max_gap_s * settings.rate_hz < 1.0) {
    throw std::invalid_argument(
        "ResamplerSettings.max_gap_s must be at least one output period (1 / rate_hz)");
  }
  if (settings.max_gap_s * settings.rate_hz > 1e7) {
    throw std::invalid_argument(
        "ResamplerSettings.max_gap_s * rate_hz must be at most 1e7 (output buffer size)");
  }
}

}  // namespace apmap
