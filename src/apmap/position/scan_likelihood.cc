#include "apmap/position/scan_likelihood.h"

#include <stdexcept>

namespace apmap::position {

void Validate(const LikelihoodSettings& s) {
  const bool ok =
      s.sigma_rssi_db > 0.0 && s.sigma_c_unfitted_db >= 0.0 && s.height_offset_m >= 0.0 &&
      s.outlier_fraction > 0.0 && s.outlier_fraction < 1.0 && s.rssi_span_db > 0.0 &&
      std::isfinite(s.detection_threshold_dbm) && s.miss_probability > 0.0 &&
      s.miss_probability < 1.0 && s.floor_attenuation_db >= 0.0 && s.floor_height_m >= 0.0 &&
      s.walker_speed_mps >= 0.0 &&
      std::isfinite(s.sigma_rssi_db + s.sigma_c_unfitted_db + s.height_offset_m + s.rssi_span_db +
                    s.floor_attenuation_db + s.floor_height_m + s.walker_speed_mps);
  if (!ok) {
    throw std::invalid_argument(
        "LikelihoodSettings: need sigma_rssi_db > 0, sigma_c_unfitted_db >= 0, "
        "height_offset_m >= 0, 0 < outlier_fraction < 1, rssi_span_db > 0, finite "
        "detection_threshold_dbm, 0 < miss_probability < 1, floor_attenuation_db >= 0, "
        "floor_height_m >= 0, walker_speed_mps >= 0, all finite");
  }
}

}  // namespace apmap::position
