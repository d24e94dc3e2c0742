// Noise parameters read from an Allan deviation curve (thesis §3.2.1–3.2.3, Tables 3.4/3.6;
// IEEE Std 952-1997 Annex C; El-Sheimy et al. 2008).
//
// For rate data whose noise is white (density N) plus a random-walk bias (density K), the Allan
// variance is σ²(τ) = N²/τ + K²·τ/3. Read-outs:
// - random walk N (ARW for a gyroscope, VRW for an accelerometer): the line of slope −½ fitted
//   (in log–log, slope fixed) through the points with τ ≤ white_tau_max_s, read at τ = 1 s.
//   Unit: rate unit·√s (= rate unit/√Hz), e.g. rad/s/√Hz = rad/√s.
// - bias instability: the minimum of the curve ("raw", as the thesis reports it, with the τ at
//   which it occurs) and the IEEE value min/0.664 (flicker noise: σ = B·√(2 ln 2/π)).
//   Unit: rate unit.
// - rate random walk K: the line of slope +½, σ = K·√(τ/3), fitted through τ ≥ rrw_tau_factor ×
//   τ_min. Unit: rate unit/√s (rad/s²/√Hz).
// - a weighted least-squares fit of σ²(τ) = N²/τ + K²τ/3 over every point, weights 1/σ⁴
//   (i.e. relative residuals), as ../shared/data/allan/generated/imu_param_expected.json.
// The fitted line's value at 1 s and the curve value at 1 s (log–log interpolation, the
// thesis' own read-out) are both reported.
#pragma once

#include <string>

#include "apmap/imu/allan.h"

namespace apmap::imu {

struct LineFit {
  double value = 0.0;     // N (value at τ = 1 s) or K
  double tau_lo_s = 0.0;  // τ range of the points used
  double tau_hi_s = 0.0;
  int points = 0;
  bool usable = false;  // false when no point lies in the range
};

struct NoiseReadoutOptions {
  double white_tau_max_s = 1.0;  // −½ line through τ ≤ this (s), > 0
  double rrw_tau_factor = 4.0;   // +½ line through τ ≥ this × τ_min, ≥ 1
};

struct NoiseReadout {
  LineFit random_walk;         // N, rate unit·√s
  double value_at_1s = 0.0;    // curve at τ = 1 s (log–log interpolated); NaN outside range
  double min_deviation = 0.0;  // raw minimum (thesis' "bias instability"), rate unit
  double tau_at_min_s = 0.0;
  double bias_instability = 0.0;      // IEEE: min/0.6642824702, rate unit
  LineFit rate_random_walk;           // K, rate unit/√s
  double wls_white = 0.0;             // N from the weighted fit
  double wls_rate_random_walk = 0.0;  // K from the weighted fit
  bool wls_usable = false;
};

// √(2 ln 2 / π): ADEV floor of flicker noise relative to its bias-instability coefficient.
inline constexpr double kFlickerFloorFactor = 0.6642824702;

// Throws std::invalid_argument for an empty curve or bad options.
NoiseReadout ReadNoise(const AllanCurve& curve, const NoiseReadoutOptions& options = {});

// Thesis §4.2.1 conversions between Allan read-outs and per-sample simulation sigmas, for a
// sampling period dt_s:
//   σ_wn = RW/√δt           (RW in unit·√s → σ_wn in unit, per sample)
//   σ_bi = √(δt/t)·BI       (BI in unit read at averaging time t → per-sample random-walk step)
// and the random-walk density form σ_rw = K·√δt. A bias driven by σ_bi steps is a rate random
// walk of density K = σ_bi/√δt = BI/√t, whose own Allan deviation is BI·√(τ/(3t)).
double WhiteSigmaFromRandomWalk(double random_walk, double dt_s);
double RandomWalkFromWhiteSigma(double sigma_wn, double dt_s);
double BiasStepSigmaFromInstability(double bias_instability, double tau_at_s, double dt_s);
double InstabilityFromBiasStepSigma(double sigma_bi, double tau_at_s, double dt_s);
double BiasStepSigmaFromRateRandomWalk(double k, double dt_s);
double RateRandomWalkFromBiasStepSigma(double sigma_rw, double dt_s);

}  // namespace apmap::imu
