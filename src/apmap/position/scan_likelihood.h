// The likelihood of one WiFi scan at a candidate phone position, given the AP map (issue 10).
//
// Heard AP i with reading R_i, at candidate position p on floor f (AP on floor g_i, Δ = |f − g_i|):
//   d²  = |p − â_i|² + h² + (Δ·H)²                 h: AP above the phone, H: floor height
//   μ_i = C_i − 5 n_i log10(d² + σ_p²) − Δ·FAF     thesis (9.1.1) + Seidel & Rappaport's
//                                                  floor attenuation factor (IEEE TAP 1992)
//   σ_i² = σ_R² + σ_C² [unfitted] + s_i² σ_p² / (d² + 2.4 σ_p²),   s_i = 10 n_i / ln 10
// These are the first two moments of the log distance to an AP whose true place is
// a ~ N(â, σ_p² I) (σ_p: its map r95 / 2.448, plus the distance the phone walked since a cached
// reading was taken, v·age), matched at both ends: far away (d ≫ σ_p) ln|p − a| ≈ ln d with
// variance σ_p²/d² (the radial component; dμ/d ln d = −s); at the estimate itself the distance
// is Rayleigh(σ_p): E ln = ln σ_p + 0.06 and Var ln = π²/24 = 1/2.4. So an AP with a vague
// place neither pins a strong reading to its estimate nor gets a needle-sharp ring.
//   L_i(p) = (1 − ε) N(R_i; μ_i, σ_i²) + ε / W
// The uniform part (weight ε over a span of W dB) is the AP that moved, was replaced or is
// heard through an open door: a reading far off its ring costs at most log(ε/W) instead of
// growing quadratically (a heavy-tailed mixture, the robust choice of e.g. Thrun, Burgard & Fox,
// Probabilistic Robotics §6.3 for range sensors).
//
// A site of the map heard by none of its BSSIDs (negative information, thesis §11.2.4):
//   P(miss | p) = q + (1 − q) Φ((R_th − μ(p)) / σ(p))
// with the loudest of the site's BSSIDs; R_th the detection threshold (phones report down to
// about −90…−95 dBm) and q the chance that an audible AP is missed anyway (busy channel, short
// dwell, an AP switched off or removed since the map was made — q bounds what a missing AP
// can cost: log q).
//
// Readings of several BSSIDs of one site share one propagation path (their shadowing is the
// same), so each site's log-likelihood is the mean over its heard BSSIDs, not the sum.
#pragma once

#include <cmath>

#include "apmap/position/ap_map.h"

namespace apmap::position {

struct LikelihoodSettings {
  // Log-normal shadowing about the fitted curve, dB, > 0: indoor values 4–8 dB (Seidel &
  // Rappaport 1992; thesis §9.2: 5–7 dB about its fits); 6 dB, the middle, because one scan
  // also carries the body's shadowing that the map's fits average out.
  double sigma_rssi_db = 6.0;
  // Extra spread of C for an AP with the map's default (C, n), dB, ≥ 0: the spread of fitted C
  // between APs of one site (docs/locate.md, site prior on C: 5 dB); 6 rounds it up for n.
  double sigma_c_unfitted_db = 6.0;
  double height_offset_m = 1.0;            // h, m, ≥ 0: as the AP fitters (docs/locate.md)
  double outlier_fraction = 0.1;           // ε in (0, 1)
  double rssi_span_db = 80.0;              // W, dB, > 0: readings lie in about [−100, −20] dBm
  double detection_threshold_dbm = -90.0;  // R_th
  double miss_probability = 0.2;       // q in (0, 1): Android scans miss ~10–30 % of audible APs
  double floor_attenuation_db = 15.0;  // FAF per floor, dB, ≥ 0 (Seidel & Rappaport: 13–16)
  double floor_height_m = 4.0;         // H, m, ≥ 0
  double walker_speed_mps = 1.4;       // v, m/s, ≥ 0: walking speed (Bohannon 1997)
};

// One AP as seen from one candidate floor, everything but the position precomputed.
struct RingTerm {
  double x_m = 0.0, y_m = 0.0;
  double c_dbm = 0.0;      // C − Δ·FAF
  double half_10n = 0.0;   // 5 n: μ = c − 5 n log10(d²)
  double slope2 = 0.0;     // s² = (10 n / ln 10)²
  double var_fixed = 0.0;  // σ_R² (+ σ_C²)
  double var_pos = 0.0;    // σ_p², m²
  double vertical2 = 0.0;  // h² + (Δ·H)², m²
  double rssi_dbm = 0.0;   // the reading (heard terms)
  double weight = 1.0;     // 1 / (BSSIDs heard of its site)
};

// 1 / Var(ln r) of a Rayleigh-distributed r: 24 / π².
inline constexpr double kRayleighLogVarianceInverse = 2.4317084074161816;

inline void RingMeanAndVariance(const RingTerm& t, double x_m, double y_m, double& mu_dbm,
                                double& var_db2) {
  const double dx = x_m - t.x_m, dy = y_m - t.y_m;
  const double d2 = dx * dx + dy * dy + t.vertical2;
  mu_dbm = t.c_dbm - t.half_10n * std::log10(d2 + t.var_pos);
  var_db2 = t.var_fixed + t.slope2 * t.var_pos / (d2 + kRayleighLogVarianceInverse * t.var_pos);
}

// log L_i(p) of a heard reading, weighted; log_inlier = log(1 − ε), log_outlier = log(ε / W).
inline double HeardLogLikelihood(const RingTerm& t, double x_m, double y_m, double log_inlier,
                                 double log_outlier) {
  double mu = 0.0, var = 0.0;
  RingMeanAndVariance(t, x_m, y_m, mu, var);
  const double z = t.rssi_dbm - mu;
  constexpr double kLog2Pi = 1.8378770664093453;
  const double a = log_inlier - 0.5 * (z * z / var + std::log(var) + kLog2Pi);
  // log(e^a + e^b); a part below e^−36 of the other (< 1e-15 relative) is left out.
  constexpr double kNegligible = 36.0;
  if (a - log_outlier > kNegligible) return t.weight * a;
  if (log_outlier - a > kNegligible) return t.weight * log_outlier;
  const double hi = a > log_outlier ? a : log_outlier, lo = a > log_outlier ? log_outlier : a;
  return t.weight * (hi + std::log1p(std::exp(lo - hi)));
}

// log P(miss | p) of a site heard by none of its BSSIDs.
inline double MissLogLikelihood(const RingTerm& t, double x_m, double y_m, double threshold_dbm,
                                double q) {
  double mu = 0.0, var = 0.0;
  RingMeanAndVariance(t, x_m, y_m, mu, var);
  const double u = (mu - threshold_dbm) / std::sqrt(2.0 * var);
  if (u > 6.0) return std::log(q);  // erfc(6) = 2e-17: audible for sure
  return std::log(q + (1.0 - q) * 0.5 * std::erfc(u));
}

// The term of map AP a seen from a candidate floor floors_apart (≥ 0) floors away, for a reading
// age_s (≥ 0; NaN or negative: 0) seconds old: everything above but the position and the
// reading (rssi_dbm = 0, weight = 1). Shared by LocateScan and the particle filter.
RingTerm MakeRingTerm(const ResolvedAp& a, int floors_apart, const LikelihoodSettings& settings,
                      double age_s);

// Throws std::invalid_argument naming the rule when a value is outside its range.
void Validate(const LikelihoodSettings& settings);

}  // namespace apmap::position
