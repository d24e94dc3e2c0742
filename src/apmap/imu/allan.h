// Allan deviation and its relatives (thesis §3.2.1; NIST SP 1065, Riley 2008, §5.2).
//
// Input is rate data y_k (gyroscope rad/s, accelerometer m/s²) sampled every τ0 seconds, or
// phase data x_k (the integral of y: x_{k+1} = x_k + τ0·y_k). Everything is computed on phase;
// PhaseFromRate removes the mean of y first (it cancels in every statistic below, and keeps the
// phase small so double precision suffices for 10⁷ samples). With M rate samples there are
// N = M + 1 phase points, and for averaging factor m (τ = m·τ0), with the second difference
// d2_i = x_{i+2m} − 2x_{i+m} + x_i and third difference d3_i = x_{i+3m} − 3x_{i+2m} + 3x_{i+m} −
// x_i:
//
//   ADEV²  = Σ_{i = 0, m, 2m, …} d2_i² / (2τ²·n),   n = ⌊M/m⌋ − 1          (non-overlapping)
//   OADEV² = Σ_{i = 0 … n−1}     d2_i² / (2τ²·n),   n = M − 2m + 1          (overlapping)
//   MDEV²  = Σ_j (Σ_{i=j}^{j+m−1} d2_i)² / (2m²τ²·n), n = M − 3m + 2         (modified)
//   TDEV   = τ·MDEV/√3                                                      (time deviation)
//   HDEV²  = Σ_{i = 0, m, …} d3_i² / (6τ²·n),   n = ⌊M/m⌋ − 2               (Hadamard)
//   OHDEV² = Σ_{i = 0 … n−1} d3_i² / (6τ²·n),   n = M − 3m + 1              (overlapping)
//   TOTDEV²= Σ_{i=1}^{N−2} d2*_i² / (2τ²(N−2)), on the phase extended by reflection at both
//            ends, x*_{−j} = 2x_0 − x_j and x*_{N−1+j} = 2x_{N−1} − x_{N−1−j} (SP 1065 §5.2.11).
//
// The thesis' formula (§3.2.1, bins of τ, differences of successive bin means) is ADEV.
// Cost: one O(N) pass per τ; the overlapping statistics process all τ block by block so that
// the phase stays in cache (see docs/performance.md). Term counts match allantools/Stable32
// exactly (tests/imu/allan_test.cc checks NBS14 and the allantools reference files).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace apmap::imu {

enum class AllanStatistic {
  kAdev,    // non-overlapping Allan deviation (thesis §3.2.1)
  kOadev,   // overlapping Allan deviation
  kMdev,    // modified Allan deviation
  kTdev,    // time deviation τ·MDEV/√3 (unit: rate unit × s)
  kHdev,    // non-overlapping Hadamard deviation
  kOhdev,   // overlapping Hadamard deviation
  kTotdev,  // total deviation
};

// "adev", "oadev", ...; ParseAllanStatistic returns false for an unknown name.
std::string_view ToString(AllanStatistic statistic);
bool ParseAllanStatistic(std::string_view name, AllanStatistic& statistic);

// Number of terms of statistic at averaging factor m for M rate samples (0 when τ is too long).
std::int64_t TermCount(AllanStatistic statistic, std::int64_t rate_samples, std::int64_t m);

// Largest averaging factor with at least one term (TOTDEV: M, thanks to the reflection).
std::int64_t MaxAveragingFactor(AllanStatistic statistic, std::int64_t rate_samples);

// How τ values are chosen. Octave: m = 1, 2, 4, …; decade: m = 1, 2, 4, 10, 20, 40, … (as
// allantools); all: every m, but at most max_all_taus of them, then log-spaced (the cap keeps
// "all" at O(N·cap) for long logs).
enum class TauSpacing { kOctave, kDecade, kAll };

// Averaging factors for spacing, keeping only m with at least 2 terms (TOTDEV: m ≤ M), as
// allantools does, ascending and unique.
std::vector<std::int64_t> AveragingFactors(TauSpacing spacing, AllanStatistic statistic,
                                           std::int64_t rate_samples,
                                           std::size_t max_all_taus = 1000);

// Averaging factors for explicit τ values (s): m = round(τ/τ0), m ≥ 1, unique, ascending.
// Throws std::invalid_argument for a τ ≤ 0 or non-finite, or when round(τ/τ0) < 1.
std::vector<std::int64_t> AveragingFactorsForTaus(std::span<const double> taus_s, double tau0_s);

// Phase x (length M + 1, x_0 = 0) of rate samples y with their mean removed: x_{k+1} = x_k +
// τ0·(y_k − ȳ), in double (rounding cancels in the differences; see allan.cc).
std::vector<double> PhaseFromRate(std::span<const double> rate, double tau0_s);

struct AllanPoint {
  std::int64_t m = 0;      // averaging factor
  double tau_s = 0.0;      // m·τ0
  double deviation = 0.0;  // in the unit of the rate data (TDEV: × s)
  std::int64_t terms = 0;  // number of terms averaged (as allantools/Stable32 "n")
  // 68.3 % confidence interval: simple form deviation·(1 ∓ 1/√terms), clamped at 0.
  double simple_lo = 0.0;
  double simple_hi = 0.0;
  // Equivalent degrees of freedom (NIST SP 1065 Table 5 approximations, for the noise type
  // alpha given in AllanOptions) and the chi-squared interval σ·√(edf/χ²); 0 when not available.
  double edf = 0.0;
  double edf_lo = 0.0;
  double edf_hi = 0.0;
};

struct AllanCurve {
  AllanStatistic statistic = AllanStatistic::kOadev;
  double tau0_s = 0.0;
  std::int64_t rate_samples = 0;  // M
  std::vector<AllanPoint> points;
};

struct AllanOptions {
  AllanStatistic statistic = AllanStatistic::kOadev;
  // Power-law noise exponent α used for the EDF (S_y ∝ f^α): 0 white rate noise (ARW/VRW),
  // −1 flicker (bias instability), −2 random-walk rate (RRW), 1 or 2 phase noise. kAutoAlpha:
  // from the local slope μ of the curve (α = −2·slope − 1, rounded, clamped to [−2, 2]).
  static constexpr int kAutoAlpha = 99;
  int alpha = kAutoAlpha;
  double confidence = 0.683;  // two-sided probability of the EDF interval, in (0, 1)
};

// Deviation of phase data at the given averaging factors. Throws std::invalid_argument for
// τ0 ≤ 0, a non-finite phase value, fewer than 3 phase points, or an m with no term for this
// statistic ("log too short for τ = …").
AllanCurve ComputeDeviation(std::span<const double> phase, double tau0_s,
                            std::span<const std::int64_t> m_list, const AllanOptions& options);

// Rate data y (consumed): turned into its phase in place (no second 8·M-byte buffer), then
// ComputeDeviation. Same results as ComputeDeviationOfRate.
AllanCurve ComputeDeviationOfRateInPlace(std::vector<double>&& rate, double tau0_s,
                                         std::span<const std::int64_t> m_list,
                                         const AllanOptions& options);

// Convenience: rate data → PhaseFromRate → ComputeDeviation.
AllanCurve ComputeDeviationOfRate(std::span<const double> rate, double tau0_s,
                                  std::span<const std::int64_t> m_list,
                                  const AllanOptions& options);

}  // namespace apmap::imu
