// One AP's position from the log-distance model plus a Gaussian-process model discrepancy: the
// default estimator of `apmap locate` (issue 8).
//
// Why: indoor RSSI departs from the log-distance law in a spatially structured way (a shelf,
// a wall, the antenna pattern under a ceiling AP). Fitted with independent residuals, that
// structure is "explained" by moving the AP — off the surveyed path, outward, with a higher C —
// and the fit's likelihood then claims a precision it does not have (issue 8: the fit's
// likelihood at its estimate beat the truth's by a median of 18 log units; 34 % coverage of
// the 95 % regions). Treating the misfit as a correlated random field lets it stay a misfit.
//
// Model, per bin_m square i at m_i with mean RSSI y_i (Rasmussen & Williams 2006, §2.7: a GP
// with explicit basis functions; Gudmundson 1991: spatially correlated shadowing):
//   y_i = C − 10·n·log10 r_i(p) + f(m_i) + ε_i,   r_i(p) = √(|p − m_i|² + h²),
//   f ~ GP(0, σ_f² exp(−|m − m'|²/(2ℓ²))),   ε_i ~ N(0, σ_n²).
// For a fixed covariance K the log-likelihood of p with (C, n) profiled out by generalised
// least squares is
//   L(p) = −½ (y − X β̂)ᵀ K⁻¹ (y − X β̂) − ½ log det(Xᵀ K⁻¹ X),   X = [1, −10 log10 r(p)],
// the restricted (REML) form, which does not reward positions whose basis happens to soak up
// more variance. n is kept in [n_min, n_max] (clamp, re-solve C: the problem is convex).
// 1. Bins: bin_m squares (mean position and RSSI), the bin growing by 1.5× until at most
//    max_bins remain (cost O(N³)); coarser bins rather than the strongest ones, because
//    choosing bins by their own RSSI biases the slope flat (issue 8).
// 2. Covariance and height: (ℓ, σ_f, σ_n) and h ∈ {0.5 … 2.5 m} maximise the REML likelihood
//    on grids at the current position (one eigendecomposition of the correlation matrix per ℓ
//    makes every (σ_f, σ_n, h) triple O(N)), starting at the strongest bin. h is fitted because
//    a ceiling AP 2–2.5 m above the phone gives a flat top a fixed h = 1 m can only explain by
//    moving the AP (issue 8's outward push near the AP); far away h does not matter.
// 2b. Prior on the position: a mixture, weight place_prior_weight, of "near the reading
//    places" (the bins blurred by a Gaussian of place_prior_m) and uniform over the search box.
//    Issue 8's diagnosis of 185 real transmitters found about three quarters within 2 m of a
//    reading place (surveys are walked where the APs are); σ = 1.5 m puts 63 % of that
//    component within 2 m of its place. The uniform quarter keeps APs outside the walked area
//    reachable (the thesis office test's AP5/AP6).
// 3. Position: L(p) + log prior on a coarse grid (coarse_m, at most max_coarse_cells, over the
//    bins' box + margin_m), then zooming: the keep_cells best cells are split 4 × 4, level by
//    level, down to res_m; then step 2 again at the new best and step 3 once more (one
//    fixed-point iteration).
// 4. Uncertainty: the 95 % highest-posterior region of the posterior (area95_m2,
//    r95_m = √(area/π)), at least the fine cell, and the normalised leaves (`posterior`) for
//    PosteriorRadius about another point (field_method.h uses the votes' median).
// 5. Smoothed peak: the reading place where a constant-mean GP smooth of the bins (ℓ ≤ 3 m) is
//    largest — the strongest reading without its single-scan noise, a model-free vote.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

struct FieldSettings {
  double bin_m = 0.5;            // position bins, m, > 0
  std::size_t max_bins = 200;    // bins at most (bin_m grows beyond), ≥ 3
  double height_offset_m = 1.0;  // h, m, ≥ 0 (as the joint method), when not fitted
  bool fit_height = true;        // choose h in 0.5…2.5 m with the covariance (step 2)
  double n_min = 1.5, n_max = 6.0;
  double margin_m = 30.0;              // search box = bins' box + margin, m, ≥ 0
  double coarse_m = 2.0;               // coarse grid, m, > 0
  double res_m = 0.5;                  // fine grid, m, > 0, ≤ coarse_m
  std::size_t keep_cells = 16;         // cells split 4 × 4 per zoom level
  std::size_t max_coarse_cells = 900;  // coarse_m grows beyond (speed: ~2 000 cells per search)
  int iterations = 2;                  // rounds of steps 2–3, ≥ 1
  double place_prior_m = 1.5;          // prior: near the reading places (σ, m) …
  double place_prior_weight = 0.75;    // … with this weight, else uniform over the box
  int min_points = 4;                  // bins needed (4 unknowns with C, n profiled: x, y and two)

  void Validate() const;  // throws std::invalid_argument
};

// One leaf of the position search with its share of the posterior mass (they tile the box).
struct PosteriorCell {
  double x_m = 0.0, y_m = 0.0, mass = 0.0;
  double near_share = 0.0;  // share of the near-the-readings prior component here
};

struct FieldEstimate {
  bool ok = false;  // false with fewer than min_points bins
  double x_m = 0.0, y_m = 0.0;
  double c_dbm = 0.0, n = 0.0;                             // GLS (C, n) at the estimate
  double length_m = 0.0, signal_db = 0.0, noise_db = 0.0;  // ℓ, σ_f, σ_n
  double height_m = 0.0;                                   // h used
  double peak_x_m = 0.0, peak_y_m = 0.0;  // peak of the model-free smoothed field (a bin)
  double area95_m2 = 0.0, r95_m = 0.0;
  double log_likelihood = 0.0;  // L at the estimate
  int bins = 0;
  std::vector<PosteriorCell> posterior;  // masses sum to 1
  // Posterior probability of the prior's "near the reading places" component (step 2b).
  double near_probability = 0.0;
};

// The radius of the disc about (x_m, y_m) that holds `mass` of the posterior. Unlike the
// highest-posterior area it grows with the distance of the posterior from that point, and it
// covers both modes of a mirror-ambiguous posterior (an AP beside a straight walk).
double PosteriorRadius(const FieldEstimate& f, double x_m, double y_m, double mass = 0.95);

// c_prior_dbm: an optional prior C ~ N(c_prior_dbm, c_prior_std_db²) (the site prior of
// ap_locator.h; NaN: none).
FieldEstimate EstimateField(std::span<const Reading> readings, const FieldSettings& settings = {},
                            double c_prior_dbm = std::numeric_limits<double>::quiet_NaN(),
                            double c_prior_std_db = 5.0);
// The same for Measurements (converted: reading.h).
FieldEstimate EstimateField(std::span<const Measurement> measurements,
                            const FieldSettings& settings = {},
                            double c_prior_dbm = std::numeric_limits<double>::quiet_NaN(),
                            double c_prior_std_db = 5.0);

}  // namespace apmap::locate
