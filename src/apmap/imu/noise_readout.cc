#include "apmap/imu/noise_readout.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace apmap::imu {
namespace {

// Fixed-slope log-log line through the points in [lo, hi]: log σ = log c + slope·log τ; returns
// c = geometric mean of σ/τ^slope.
LineFit FitFixedSlope(const AllanCurve& curve, double slope, double lo, double hi) {
  LineFit fit;
  double sum = 0.0;
  for (const AllanPoint& p : curve.points) {
    if (p.tau_s < lo || p.tau_s > hi || !(p.deviation > 0.0)) continue;
    sum += std::log(p.deviation) - slope * std::log(p.tau_s);
    if (fit.points == 0) fit.tau_lo_s = p.tau_s;
    fit.tau_hi_s = p.tau_s;
    ++fit.points;
  }
  if (fit.points > 0) {
    fit.value = std::exp(sum / fit.points);
    fit.usable = true;
  }
  return fit;
}

}  // namespace

NoiseReadout ReadNoise(const AllanCurve& curve, const NoiseReadoutOptions& options) {
  if (curve.points.empty()) throw std::invalid_argument("empty Allan curve");
  if (!(options.white_tau_max_s > 0.0) || !(options.rrw_tau_factor >= 1.0)) {
    throw std::invalid_argument("bad noise read-out options");
  }
  NoiseReadout out;
  out.random_walk = FitFixedSlope(curve, -0.5, 0.0, options.white_tau_max_s);
  // Minimum.
  std::size_t k_min = 0;
  for (std::size_t k = 1; k < curve.points.size(); ++k) {
    if (curve.points[k].deviation < curve.points[k_min].deviation) k_min = k;
  }
  out.min_deviation = curve.points[k_min].deviation;
  out.tau_at_min_s = curve.points[k_min].tau_s;
  out.bias_instability = out.min_deviation / kFlickerFloorFactor;
  // +½ line: σ = K·√(τ/3) ⇔ log σ = log(K/√3) + ½ log τ.
  LineFit rrw = FitFixedSlope(curve, 0.5, options.rrw_tau_factor * out.tau_at_min_s,
                              std::numeric_limits<double>::infinity());
  rrw.value *= std::sqrt(3.0);
  out.rate_random_walk = rrw;
  // Value at 1 s.
  out.value_at_1s = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < curve.points.size(); ++k) {
    const AllanPoint& b = curve.points[k];
    if (b.tau_s == 1.0) {
      out.value_at_1s = b.deviation;
      break;
    }
    if (k > 0 && curve.points[k - 1].tau_s < 1.0 && b.tau_s > 1.0) {
      const AllanPoint& a = curve.points[k - 1];
      const double w = -std::log(a.tau_s) / std::log(b.tau_s / a.tau_s);
      out.value_at_1s = std::exp((1.0 - w) * std::log(a.deviation) + w * std::log(b.deviation));
      break;
    }
  }
  // Weighted least squares on σ² = A/τ + B·τ/3 with weights 1/σ⁴ (normal equations, 2×2).
  double s11 = 0.0, s12 = 0.0, s22 = 0.0, b1 = 0.0, b2 = 0.0;
  for (const AllanPoint& p : curve.points) {
    if (!(p.deviation > 0.0)) continue;
    const double y = p.deviation * p.deviation;
    const double w = 1.0 / (y * y);
    const double f1 = 1.0 / p.tau_s, f2 = p.tau_s / 3.0;
    s11 += w * f1 * f1;
    s12 += w * f1 * f2;
    s22 += w * f2 * f2;
    b1 += w * f1 * y;
    b2 += w * f2 * y;
  }
  const double det = s11 * s22 - s12 * s12;
  if (det > 0.0 && std::isfinite(det)) {
    const double a = (s22 * b1 - s12 * b2) / det;
    const double b = (s11 * b2 - s12 * b1) / det;
    out.wls_white = a > 0.0 ? std::sqrt(a) : 0.0;
    out.wls_rate_random_walk = b > 0.0 ? std::sqrt(b) : 0.0;
    out.wls_usable = a > 0.0 && b > 0.0;
  }
  return out;
}

double WhiteSigmaFromRandomWalk(double random_walk, double dt_s) {
  return random_walk / std::sqrt(dt_s);
}
double RandomWalkFromWhiteSigma(double sigma_wn, double dt_s) { return sigma_wn * std::sqrt(dt_s); }
double BiasStepSigmaFromInstability(double bias_instability, double tau_at_s, double dt_s) {
  return std::sqrt(dt_s / tau_at_s) * bias_instability;
}
double InstabilityFromBiasStepSigma(double sigma_bi, double tau_at_s, double dt_s) {
  return sigma_bi * std::sqrt(tau_at_s / dt_s);
}
double BiasStepSigmaFromRateRandomWalk(double k, double dt_s) { return k * std::sqrt(dt_s); }
double RateRandomWalkFromBiasStepSigma(double sigma_rw, double dt_s) {
  return sigma_rw / std::sqrt(dt_s);
}

}  // namespace apmap::imu
