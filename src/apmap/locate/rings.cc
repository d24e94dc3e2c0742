#include "apmap/locate/rings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "apmap/core/units.h"

namespace apmap::locate {

void RingSettings::Validate() const {
  if (!std::isfinite(model.c_dbm) || !(model.n > 0.0) || !std::isfinite(model.n)) {
    throw std::invalid_argument("path-loss model needs finite C and n > 0");
  }
  if (!(sigma_const_m > 0.0) || !(sigma_per_distance >= 0.0) || !(sigma_per_error >= 0.0) ||
      !std::isfinite(sigma_const_m + sigma_per_distance + sigma_per_error)) {
    throw std::invalid_argument("sigma = a + b*d + c*e needs a > 0, b >= 0, c >= 0");
  }
  if (!(max_distance_m > 0.0) || !(truncation_sigmas >= 1.0)) {
    throw std::invalid_argument("max distance must be > 0 and truncation >= 1 sigma");
  }
}

RingSet BuildRings(std::span<const Reading> measurements, const RingSettings& settings,
                   double ref_x_m, double ref_y_m) {
  RingSet rings;
  rings.ref_x_m = ref_x_m;
  rings.ref_y_m = ref_y_m;
  rings.fusion = settings.fusion;
  rings.count = measurements.size();
  rings.q_cut =
      settings.fusion == Fusion::kSum
          ? static_cast<float>(0.5 * settings.truncation_sigmas * settings.truncation_sigmas)
          : std::numeric_limits<float>::infinity();
  const std::size_t padded = (rings.count + RingSet::kPad - 1) / RingSet::kPad * RingSet::kPad;
  rings.x.assign(padded, 0.0f);
  rings.y.assign(padded, 0.0f);
  rings.d.assign(padded, 0.0f);
  rings.c.assign(padded, 0.0f);
  rings.w.assign(padded, 0.0f);
  const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * kPi);
  for (std::size_t k = 0; k < rings.count; ++k) {
    const Reading& m = measurements[k];
    const double d = std::min(settings.model.DistanceFromRssi(m.rssi_dbm), settings.max_distance_m);
    const double sigma = settings.sigma_const_m + settings.sigma_per_distance * d +
                         settings.sigma_per_error * std::max(m.e_m, 0.0);
    rings.x[k] = static_cast<float>(m.x_m - ref_x_m);
    rings.y[k] = static_cast<float>(m.y_m - ref_y_m);
    rings.d[k] = static_cast<float>(d);
    rings.c[k] = static_cast<float>(0.5 / (sigma * sigma));
    rings.w[k] = static_cast<float>(settings.fusion == Fusion::kSum ? inv_sqrt_2pi / sigma
                                                                    : -std::log(sigma));
  }
  return rings;
}

RingSet BuildRings(std::span<const Measurement> measurements, const RingSettings& settings,
                   double ref_x_m, double ref_y_m) {
  return BuildRings(ToReadings(measurements), settings, ref_x_m, ref_y_m);
}

}  // namespace apmap::locate
