#include "apmap/imu/drift_curve_at.h"

#include <cstddef>

namespace apmap::imu {

double MeanDriftAt(const DriftCurve& curve, double t_s) {
  for (std::size_t k = 0; k < curve.t_s.size(); ++k) {
    if (curve.t_s[k] >= t_s - 1e-9) return curve.mean_drift_m[k];
  }
  return curve.mean_drift_m.empty() ? 0.0 : curve.mean_drift_m.back();
}

}  // namespace apmap::imu
