// One "ring" per measurement (thesis §9.3.2): measurement k at (x_k, y_k) with RSSI R_k says
// the AP lies near the circle of radius d(k) = 10^((C − R_k)/(10 n)) around it, with a
// Gaussian spread σ(d, e) = a + b·d + c·e (thesis §10.1.3: a = 5 m, b = 1/3, c = 1).
// For a cell at distance r from the measurement, Δd = r − d(k) and
//   thesis sum     (kSum):           p = 1/(√(2π)σ) · exp(−Δd²/(2σ²)),   G = Σ_k p
//   log-likelihood (kLogLikelihood): ℓ = −ln σ − Δd²/(2σ²),             L = Σ_k ℓ
// (the product of the ring densities, in logs; the constant −½ln 2π per ring is dropped).
//
// Rings are stored as padded structure-of-arrays in float, positions relative to a reference
// point (the grid origin) so that float keeps ~10 µm precision for grids a few km wide.
// Padding rings have weight 0 and contribute exactly 0 in both fusions.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/reading.h"
#include "apmap/radio/path_loss.h"

namespace apmap::locate {

enum class Fusion { kSum, kLogLikelihood };

struct RingSettings {
  radio::PathLossModel model;             // C, n of (9.1.2); thesis defaults −30 dBm, 3.75
  double sigma_const_m = 5.0;             // a in σ = a + b·d + c·e, m, > 0
  double sigma_per_distance = 1.0 / 3.0;  // b, ≥ 0
  double sigma_per_error = 1.0;           // c, ≥ 0 (e = measurement position error)
  double max_distance_m = 1000.0;         // d(k) is clamped to this (very weak RSSI), m, > 0
  Fusion fusion = Fusion::kSum;
  // Ring truncation (kSum only): a ring contributes nothing where |Δd| > k·σ. What is dropped
  // from a cell is at most Σ_k e^(−k²/2)/(√(2π)σ_k) — e^(−12.5) = 3.7e-6 of the sum of the
  // rings' peak values for the default k = 5.
  double truncation_sigmas = 5.0;

  void Validate() const;  // throws std::invalid_argument
};

struct RingSet {
  static constexpr std::size_t kPad = 8;
  std::vector<float> x, y;  // ring centre relative to (ref_x_m, ref_y_m), m
  std::vector<float> d;     // ring radius d(k), m
  std::vector<float> c;     // 1/(2σ²), 1/m²
  std::vector<float> w;     // kSum: 1/(√(2π)σ); kLogLikelihood: −ln σ
  std::size_t count = 0;    // real rings (the arrays are padded to a multiple of kPad)
  double ref_x_m = 0.0, ref_y_m = 0.0;
  Fusion fusion = Fusion::kSum;
  float q_cut = 12.5f;  // truncation in q = Δd²/(2σ²) (= k²/2); +inf for log-likelihood

  std::size_t padded() const { return x.size(); }
};

// Rings of the measurements (non-finite RSSI/position/error measurements must have been
// removed by the caller; e is clamped to ≥ 0).
RingSet BuildRings(std::span<const Reading> readings, const RingSettings& settings, double ref_x_m,
                   double ref_y_m);
RingSet BuildRings(std::span<const Measurement> measurements, const RingSettings& settings,
                   double ref_x_m, double ref_y_m);  // converted (reading.h)

}  // namespace apmap::locate
