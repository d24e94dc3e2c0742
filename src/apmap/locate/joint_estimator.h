// Joint estimation of an AP's position and its own path-loss parameters (x, y, C, n), the
// thesis' main weakness being one global n for every AP (§11.1.2).
//
// Model, per (binned) measurement position m_k with mean RSSI R_k:
//   R_k = C − 10·n·log10 r_k,   r_k = sqrt(|p − m_k|² + h²)
// h is a vertical AP–phone offset (APs sit on ceilings or shelves, phones in hands); it also
// removes the singularity at r = 0.
//
// 1. Bin: measurements whose positions fall in one bin_m square are merged into their mean
//    position and mean RSSI, each bin weighing one (bin_m doubles until ≤ max_bins bins, so a
//    busy AP costs at most max_cells × max_bins model evaluations). Repeated scans at one spot
//    share the same shadowing, so counting them as independent would overweight oft-visited places.
// 1b. Near window: only bins within near_window_db of the strongest bin are fitted. 20 dB is
//    3–10× the distance of the strongest bin for n = 2…4; farther readings sit near the
//    receiver's sensitivity (only the lucky upward fades are reported, biasing them high) and
//    are dominated by multipath, so they bend the fitted line rather than inform the position.
//    At least the min_points strongest bins are kept (a loud AP heard mostly from afar).
// 2. Profile grid (global search, no starting point needed): for every cell p the best (C, n)
//    is linear least squares in closed form, constrained to n ∈ [n_min, n_max] and
//    C ∈ [c_min, c_max] (the constrained problem is convex: clamp n, re-solve C, clamp C,
//    re-solve n). SSR(p) gives the profile log-likelihood L(p) = −SSR(p)/(2 s²) with s² the
//    residual variance at the best cell; A and the 95 % region come from exp(L).
// 3. Robust refinement: Ceres, Huber (or Cauchy) loss of scale robust_scale_db on the RSSI
//    residuals, n and C boxed as above, started from the best cell. The default Huber scale of
//    8 dB is about twice the usual indoor shadowing, so ordinary residuals are treated as least
//    squares (consistent with the grid) and only gross outliers (body blocking, a reflection)
//    are down-weighted.
// 4. Conditioning: with fewer than min_points bins there is no estimate at all (ok = false;
//    the caller falls back to the strongest sample). The refinement is reported
//    ill-conditioned (the caller keeps the grid cell, or, when that cell's fit itself is on a
//    bound of n or C, falls back further) when JᵀJ is singular, the position standard deviation
//    from (JᵀJ)⁻¹·s² exceeds max_position_std_m, or n or C ends on its bound — the known
//    failure of unconstrained fits when the AP lies outside the sampled area.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/no_value.h"
#include "apmap/locate/grid.h"
#include "apmap/locate/joint_model.h"

namespace apmap::locate {

enum class RobustLoss { kCauchy, kHuber };

struct JointSettings {
  double height_offset_m = 1.0;  // h, m, ≥ 0: typical AP-above-phone height difference
  double bin_m = 0.5;            // position bins, m, > 0
  // Only bins whose mean RSSI is within this many dB of the strongest bin are fitted (≤ 0: all).
  double near_window_db = 20.0;
  double res_m = 0.5;              // profile grid cell, m, > 0 (coarsened to ≤ max_cells)
  double margin_m = 30.0;          // profile grid = bbox + margin, m, ≥ 0
  std::size_t max_cells = 62'500;  // profile-grid cells (res coarsened beyond: 250 × 250)
  int coarse_factor = 4;           // profile grid: coarse pass on f×f blocks (≤ 1: dense)
  double coarse_window = 10.0;     // … refining blocks within this many log-units of the best
  std::size_t max_refined_blocks = 64;  // … at most this many of them (and their neighbours)
  std::size_t max_bins = 500;           // per group: bin_m doubles until at most this many (speed)
  double n_min = 1.5, n_max = 6.0;      // bounds on n (issue 4)
  double c_min_dbm = -120.0, c_max_dbm = 0.0;  // C above 0 dBm at 1 m is not physical
  double robust_scale_db = 8.0;  // loss scale, dB: ≈ 2× indoor shadowing (see step 3)
  RobustLoss loss = RobustLoss::kHuber;
  // Optional priors N(n_prior, n_prior_std²) and N(c_prior_dbm, c_prior_std_db²) (NaN: none),
  // as penalties weighted with the nominal shadowing prior_noise_db. LocateAccessPoints sets
  // them from the site (see ap_locator.h).
  double n_prior = std::numeric_limits<double>::quiet_NaN();
  double n_prior_std = 0.5;
  double c_prior_dbm = std::numeric_limits<double>::quiet_NaN();
  double c_prior_std_db = 5.0;
  double prior_noise_db = 4.0;
  int min_points = 6;  // bins needed for 4 unknowns with redundancy
  double max_position_std_m = 10.0;
  bool refine = true;  // run step 3
  // Step 2b, negative information: misses (places scanned without hearing the BSSID) lower the
  // likelihood of cells from where the AP would have been heard there (joint_model.h).
  bool negative_information = false;  // off by default: see docs/locate.md
  double miss_probability = 0.1;      // q: an audible AP missed by a scan anyway
  double miss_floor_dbm = std::numeric_limits<double>::quiet_NaN();  // NaN: weakest reading
  bool model_error = true;                                           // step 4b
  int jackknife_sectors = 8;                                         // step 5 (0: off)

  void Validate() const;  // throws std::invalid_argument
};

struct JointEstimate {
  bool ok = false;  // a position exists (grid or refined); not with fewer than min_points bins
  bool ill_conditioned = true;
  bool grid_at_bound = false;                // the best profile-grid cell has n or C on its bound
  std::string reason;                        // why ill-conditioned
  double grid_x_m = 0.0, grid_y_m = 0.0;     // best profile-grid cell
  double x_m = 0.0, y_m = 0.0;               // refined (equals grid when not refined)
  double c_dbm = 0.0, n = 0.0;               // of the first group
  std::vector<double> group_c_dbm, group_n;  // per input group (NaN: left out)
  double residual_std_db = 0.0;
  double ssr_db2 = 0.0;  // Σ residual² at the best profile-grid cell (residual_std² · dof)
  int unknowns = 4;      // 2 + 2 per group fitted
  double position_std_m = 0.0;
  double a_m2 = 0.0, area95_m2 = 0.0, r95_m = 0.0;
  double model_error_m = 0.0;        // step 4b's σ (0 when not computed)
  double jackknife_area95_m2 = 0.0;  // step 5's region alone (0 when not computed)
  int points = 0;                    // bins used
  Grid grid;                         // profile log-likelihood (when keep_grid)
};

JointEstimate EstimateJoint(std::span<const Reading> readings, const JointSettings& settings,
                            bool keep_grid = false);
JointEstimate EstimateJoint(std::span<const Measurement> measurements,
                            const JointSettings& settings,
                            bool keep_grid = false);  // converted (reading.h)

// Several BSSIDs of one physical AP (dual-band radios, virtual BSSIDs): one shared position,
// one (C, n) per group (bands differ in transmit power and loss). A group after the first
// with fewer than 3 bins is left out (its group_c_dbm/group_n stay NaN).
struct JointGroup {
  std::span<const Reading> readings;
  std::span<const MissPoint> misses = {};  // negative information (step 2b), when enabled
  double c_prior_dbm = std::numeric_limits<double>::quiet_NaN();     // NaN: settings.c_prior_dbm
  double c_prior_std_db = std::numeric_limits<double>::quiet_NaN();  // NaN: settings' std
};
JointEstimate EstimateJoint(std::span<const JointGroup> groups, const JointSettings& settings,
                            bool keep_grid = false);

}  // namespace apmap::locate
