// The likelihood of one WiFi scan at a candidate phone position, given the AP map (issue 10).
//
// Heard AP i with reading R_i, at candidate position p on floor f (AP on floor g_i, Δ = |f − g_i|):
//   d²  = |p − â_i|² + h² + (Δ·H)²                 h: AP above the phone, H: floor height
//   μ_i = C_i − 5 n_i log10(d² + σ_p²) − Δ·FAF     thesis (9.1.1) + Seidel & Rappaport's
//                                                  floor attenuation factor (IEEE TAP 1992)
//   σ_i² = (1 − ρ) σ_R² + σ_C² [unfitted] + s_i² σ_p² / (d² + 2.4 σ_p²),   s_i = 10 n_i / ln 10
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
//
// The scan's common offset. Shadowing is not independent between the links of one receiver:
// what stands around the phone (the walker's body, which absorbs 5–10 dB at 2.4 GHz, Della Rosa
// et al. 2012; shelves, the corridor's walls; the phone's orientation) is on every link, and
// the propagation models used for network planning give the shadow fading of one mobile's
// links to different transmitters a cross-correlation ρ = 0.5 (the 3GPP spatial channel model,
// TR 25.996, and the system-simulation assumptions of TR 36.814). So the shadowing σ_R is
// split into a part common to every reading of the scan, b ~ N(0, σ_b²) with σ_b² = ρ σ_R², and
// the readings' own parts, (1 − ρ) σ_R² in σ_i² above. Readings are independent only given b, so b
// is marginalised:
//   L(p) = ∫ Π_i L_i(R_i − b | p) N(b; 0, σ_b²) db
//        ≈ Π_i L_i(R_i − b̂ | p) · exp(−b̂² / 2σ_b²) / √(σ_b² H)          (Laplace)
// with b̂ the responsibility-weighted least-squares offset at p (one reweighting: γ_i the
// inlier probability of reading i at the plain weighted mean) and H = Σ ω_i γ_i / σ_i² + 1/σ_b²
// its precision (ω_i the site weight above). 40 readings then no longer pretend to be 40
// independent measurements of a distance when they share part of their error (on the MS ILC
// walks the per-scan mean residual at the true position varies by 6–8 dB from scan to scan,
// against 1 dB for independent readings: docs/position.md). The unheard sites are judged
// against the same offset (μ + b̂). ρ = 0 gives the independent model exactly.
// (The readings' total spread stays σ_R; the site weight ω_i keeps the BSSIDs of one site from
// counting as independent, as before.)
#pragma once

#include <cmath>
#include <cstddef>
#include <span>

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
  // ρ in [0, 1): the fraction of the shadowing variance σ_R² common to every reading of one
  // scan (above: 3GPP's 0.5 for the links of one mobile). 0: readings independent.
  double shadowing_correlation = 0.5;
};

// One AP as seen from one candidate floor, everything but the position precomputed.
struct RingTerm {
  double x_m = 0.0, y_m = 0.0;
  double c_dbm = 0.0;      // C − Δ·FAF
  double half_10n = 0.0;   // 5 n: μ = c − 5 n log10(d²)
  double slope2 = 0.0;     // s² = (10 n / ln 10)²
  double var_fixed = 0.0;  // (1 − ρ) σ_R² (+ σ_C²)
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

// log P(miss | p) of a site heard by none of its BSSIDs (threshold_dbm: R_th − b for a scan
// offset b).
inline double MissLogLikelihood(const RingTerm& t, double x_m, double y_m, double threshold_dbm,
                                double q) {
  double mu = 0.0, var = 0.0;
  RingMeanAndVariance(t, x_m, y_m, mu, var);
  const double u = (mu - threshold_dbm) / std::sqrt(2.0 * var);
  if (u > 6.0) return std::log(q);  // erfc(6) = 2e-17: audible for sure
  return std::log(q + (1.0 - q) * 0.5 * std::erfc(u));
}

// The constants of the likelihood, from its settings once.
struct ScanLikelihoodModel {
  explicit ScanLikelihoodModel(const LikelihoodSettings& settings);
  double log_inlier = 0.0;      // log(1 − ε)
  double log_outlier = 0.0;     // log(ε / W)
  double threshold_dbm = 0.0;   // R_th
  double miss_q = 0.0;          // q
  double offset_var_db2 = 0.0;  // σ_b² = ρ σ_R²
};

// log L(scan | p) at (x, y): the heard terms (rssi_dbm and weight set) and the unheard sites'
// terms, with the scan's common offset marginalised (above; σ_b = 0: the plain sum of
// HeardLogLikelihood and MissLogLikelihood). scratch: at least 3 · heard.size() doubles (the
// terms' μ, σ² and normalising log at p). Shared by LocateScan's cells and the particle filter's
// particles.
double ScanLogLikelihood(std::span<const RingTerm> heard, std::span<const RingTerm> unheard,
                         double x_m, double y_m, const ScanLikelihoodModel& model, double* scratch);

// The term of map AP a seen from a candidate floor floors_apart (≥ 0) floors away, for a reading
// age_s (≥ 0; NaN or negative: 0) seconds old: everything above but the position and the
// reading (rssi_dbm = 0, weight = 1). Shared by LocateScan and the particle filter.
RingTerm MakeRingTerm(const ResolvedAp& a, int floors_apart, const LikelihoodSettings& settings,
                      double age_s);

// Throws std::invalid_argument naming the rule when a value is outside its range.
void Validate(const LikelihoodSettings& settings);

}  // namespace apmap::position
