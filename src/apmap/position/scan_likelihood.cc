#include "apmap/position/scan_likelihood.h"

#include <algorithm>
#include <stdexcept>

namespace apmap::position {

RingTerm MakeRingTerm(const ResolvedAp& a, int floors_apart, const LikelihoodSettings& s,
                      double age_s) {
  constexpr double kLn10 = 2.302585092994046;
  const double vertical_m = floors_apart * s.floor_height_m;
  const double walked_m = s.walker_speed_mps * (age_s > 0.0 ? age_s : 0.0);
  const double slope = 10.0 * a.n / kLn10;
  RingTerm t;
  t.x_m = a.x_m;
  t.y_m = a.y_m;
  t.c_dbm = a.c_dbm - floors_apart * s.floor_attenuation_db;
  t.half_10n = 5.0 * a.n;
  t.slope2 = slope * slope;
  t.var_fixed = s.sigma_rssi_db * s.sigma_rssi_db +
                (a.fitted ? 0.0 : s.sigma_c_unfitted_db * s.sigma_c_unfitted_db);
  // Beyond the map's own extent (2 × 100 km) a position uncertainty means "anywhere": capped
  // there so that a huge r95 or age cannot overflow to inf/inf.
  constexpr double kMaxSigmaM = 2.0 * kMaxLocalCoordinateM;
  const double sigma_pos_m = std::min(a.sigma_pos_m, kMaxSigmaM);
  const double walked_capped_m = std::min(walked_m, kMaxSigmaM);
  t.var_pos = sigma_pos_m * sigma_pos_m + walked_capped_m * walked_capped_m;
  t.vertical2 = s.height_offset_m * s.height_offset_m + vertical_m * vertical_m;
  return t;
}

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
