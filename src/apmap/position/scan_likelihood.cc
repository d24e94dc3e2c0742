#include "apmap/position/scan_likelihood.h"

#include <algorithm>
#include <cmath>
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
  t.var_fixed = (1.0 - s.shadowing_correlation) * s.sigma_rssi_db * s.sigma_rssi_db +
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

ScanLikelihoodModel::ScanLikelihoodModel(const LikelihoodSettings& s)
    : log_inlier(std::log1p(-s.outlier_fraction)),
      log_outlier(std::log(s.outlier_fraction / s.rssi_span_db)),
      threshold_dbm(s.detection_threshold_dbm),
      miss_q(s.miss_probability),
      offset_var_db2(s.shadowing_correlation * s.sigma_rssi_db * s.sigma_rssi_db) {}

namespace {

constexpr double kLog2Pi = 1.8378770664093453;
constexpr double kNegligible = 36.0;  // as HeardLogLikelihood: e^−36 < 1e-15 relative

// log(e^a + e^b).
double LogSumExp(double a, double b) {
  if (a - b > kNegligible) return a;
  if (b - a > kNegligible) return b;
  const double hi = std::max(a, b), lo = std::min(a, b);
  return hi + std::log1p(std::exp(lo - hi));
}

}  // namespace

double ScanLogLikelihood(std::span<const RingTerm> heard, std::span<const RingTerm> unheard,
                         double x_m, double y_m, const ScanLikelihoodModel& m, double* scratch) {
  double ll = 0.0;
  double offset_db = 0.0;
  if (m.offset_var_db2 <= 0.0) {
    for (const RingTerm& t : heard) {
      ll += HeardLogLikelihood(t, x_m, y_m, m.log_inlier, m.log_outlier);
    }
  } else {
    const std::size_t n = heard.size();
    double* mu = scratch;
    double* var = scratch + n;
    double* a0 = scratch + 2 * n;  // log(1 − ε) − ½ log(2π σ_i²): the inlier term but for z²
    // b̂ by weighted least squares with the prior, then once reweighted by inlier probability.
    const double prior_precision = 1.0 / m.offset_var_db2;
    double sw = 0.0, swr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      RingMeanAndVariance(heard[i], x_m, y_m, mu[i], var[i]);
      a0[i] = m.log_inlier - 0.5 * (std::log(var[i]) + kLog2Pi);
      const double w = heard[i].weight / var[i];
      sw += w;
      swr += w * (heard[i].rssi_dbm - mu[i]);
    }
    const double b0 = swr / (sw + prior_precision);
    sw = swr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = heard[i].rssi_dbm - mu[i], z = r - b0;
      // Inlier probability 1 / (1 + e^(log_outlier − a)).
      const double excess = m.log_outlier - (a0[i] - 0.5 * z * z / var[i]);
      const double gamma = excess < -kNegligible
                               ? 1.0
                               : (excess > kNegligible ? 0.0 : 1.0 / (1.0 + std::exp(excess)));
      const double w = gamma * heard[i].weight / var[i];
      sw += w;
      swr += w * r;
    }
    const double precision = sw + prior_precision;
    offset_db = swr / precision;
    for (std::size_t i = 0; i < n; ++i) {
      const double z = heard[i].rssi_dbm - mu[i] - offset_db;
      ll += heard[i].weight * LogSumExp(a0[i] - 0.5 * z * z / var[i], m.log_outlier);
    }
    ll += -0.5 * offset_db * offset_db * prior_precision -
          0.5 * std::log(precision / prior_precision);
  }
  for (const RingTerm& t : unheard) {
    ll += MissLogLikelihood(t, x_m, y_m, m.threshold_dbm - offset_db, m.miss_q);
  }
  return ll;
}

void Validate(const LikelihoodSettings& s) {
  const bool ok =
      s.sigma_rssi_db > 0.0 && s.sigma_c_unfitted_db >= 0.0 && s.height_offset_m >= 0.0 &&
      s.outlier_fraction > 0.0 && s.outlier_fraction < 1.0 && s.rssi_span_db > 0.0 &&
      std::isfinite(s.detection_threshold_dbm) && s.miss_probability > 0.0 &&
      s.miss_probability < 1.0 && s.floor_attenuation_db >= 0.0 && s.floor_height_m >= 0.0 &&
      s.walker_speed_mps >= 0.0 && s.shadowing_correlation >= 0.0 &&
      s.shadowing_correlation < 1.0 &&
      std::isfinite(s.sigma_rssi_db + s.sigma_c_unfitted_db + s.height_offset_m + s.rssi_span_db +
                    s.floor_attenuation_db + s.floor_height_m + s.walker_speed_mps);
  if (!ok) {
    throw std::invalid_argument(
        "LikelihoodSettings: need sigma_rssi_db > 0, sigma_c_unfitted_db >= 0, "
        "height_offset_m >= 0, 0 < outlier_fraction < 1, rssi_span_db > 0, finite "
        "detection_threshold_dbm, 0 < miss_probability < 1, floor_attenuation_db >= 0, "
        "floor_height_m >= 0, walker_speed_mps >= 0, 0 <= shadowing_correlation < 1, all finite");
  }
}

}  // namespace apmap::position
