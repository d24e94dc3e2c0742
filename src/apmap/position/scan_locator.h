// Single-scan WiFi position fix against the AP map (issue 10, part 1; the use of the map the
// thesis motivates in §1 and §11.2).
//
// For every candidate floor (the floors of the heard map APs; one "unknown" floor when the map
// has none) the posterior of the phone position p is
//   π(p | scan, f) ∝ Π_sites L_site(p) · Π_unheard sites P(miss | p)       (scan_likelihood.h)
// with a uniform prior over the floor. It is searched like the AP fitter's field search
// (locate/field_estimator.cc): a coarse grid over the heard APs' box plus a margin (at most
// max_coarse_cells cells), then the keep_cells best cells are split 4 × 4, level by level,
// until cells are ≤ res_m. The leaves tile the box, so with their areas they carry the
// posterior mass. The floor is the one with the largest evidence
//   Z_f = ∫ L(p) dp / A_f     (A_f: area of floor f's AP extent plus the margin: the prior),
// and the fix is the posterior mean on that floor (the minimum-mean-square-error estimate).
//
// The 95 % radius: r_post is the 95 % quantile of the posterior distance from the fix (what a
// coverage check "truth within r95 of the fix" asks; never smaller than √(HPD area / π), the
// radius of the 95 % highest-posterior region); then two terms are added in quadrature,
//   r95² = r_post² + 2.448² (σ_d² + σ̄_p²).
// σ_d = 3 m, model discrepancy: the shadowing is a field correlated over metres (Gudmundson
// 1991: 1–5 m indoors), which the likelihood does not model in space. σ̄_p, the map's common
// error: the likelihood takes the APs' position errors as independent (each widens its own ring)
// and so averages them down, but the APs a scan hears were placed from the same stretches of
// the same survey walks, whose dead-reckoning drift and whose one-sided view (an AP heard only
// from a corridor is pulled towards it) they share; a shift common to every AP moves the fix
// by as much. So the fix keeps the used APs' σ_p, averaged with the weight of the position
// information each reading carries at the fix, (∂μ/∂d)² / σ_i² (the APs that place the fix).
// Taking the errors as fully shared is the conservative end; the shared part of a survey's
// drift is most of it over the ~30 m a scan hears.
// Last, the scale factor of the Particle Data Group (Review of Particle Physics, "Introduction:
// procedure for averaging", after Birge 1932): when the readings disagree with the model at the
// fix by more than their variances allow, the variances were too small, so the radius grows by
//   S = √max(1, χ²/ν),   χ² = Σ_i ω_i min(z_i², 25),   z_i = (R_i − b̂ − μ_i(fix)) / σ_i,
// ν = Σ ω_i − 3 (x, y and the scan offset b̂ fitted; ω_i the site weights). Where the map is
// wrong locally (APs placed from the edge of the survey, an AP that moved, a part of the
// building no survey walk reached) the fix lands where no place fits the scan, and only its
// misfit can say so: on the MS ILC walks (leave one walk out) the scans with χ²/ν > 2.5 have a
// median error of 1.2–1.7 times their r95 without S; with S, 91 % of all fixes hold the truth
// within r95 instead of 83.5 % (docs/position.md). The cap: a reading 5σ off its ring is an
// outlier to the likelihood (its mixture), and one such reading should not decide the scale
// alone (capping at 2.8σ, where the mixture's outlier part takes over, gives 89.9 %, no cap 91 %).
//
// Cost: (used readings + unheard sites) × cells likelihood terms, bounded by max_heard_sites,
// max_unheard_sites and max_coarse_cells, evaluated 16 cells at a time by ScanLikelihoodBatch
// (vectorised; equal to ScanLogLikelihood to ~1e-15 relative): 1.4 ms of CPU per scan on a
// 1 800-BSSID map (1.05 ms without negative information) on a loaded 2-core box
// (bench/position_benchmark.cc, docs/performance.md).
// ScanLocator (below) does it without allocating; LocateScan is the one-call form.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/position/ap_map.h"
#include "apmap/position/scan_likelihood.h"

namespace apmap::position {

// A scan: the readings of one completed WiFi scan (core/samples.h). age_s of a reading widens
// its ring by the distance walked since (LikelihoodSettings::walker_speed_mps).
using Scan = WifiScan;

struct ScanSettings {
  LikelihoodSettings likelihood;
  bool negative_information = true;
  // The strongest heard sites used, ≥ 1. A reading constrains the distance to ±σ d / s (s =
  // 10 n / ln 10 ≈ 13 dB): ±1.4 m for an AP 3 m away, ±18 m at 40 m, and the far ones are near
  // the sensitivity, heard only when shadowing lifts them (biased high). So beyond the
  // strongest few dozen they add cost (MS ILC scans list up to 500 BSSIDs) and little else.
  // Sites beyond the cap still count as heard (never as negative information).
  std::size_t max_heard_sites = 40;
  std::size_t max_unheard_sites = 64;  // the loudest unheard sites used, ≥ 0 (cost bound)
  double margin_m = 25.0;              // search box = heard APs' box + margin, m, > 0 (a reading at
                                       // −90 dBm from a C = −40, n = 3.5 AP is ~27 m away)
  double coarse_m = 2.0;               // coarse cells, m, > 0 (grown until ≤ max_coarse_cells)
  double res_m = 0.5;                  // finest cells, m, in (0, coarse_m]
  std::size_t max_coarse_cells = 400;  // ≥ 1 (a 40 × 40 m box at 2 m; larger boxes coarser)
  std::size_t keep_cells = 16;         // cells split per level, ≥ 1
  double discrepancy_sigma_m = 3.0;    // σ_d, m, ≥ 0 (see above)
  bool map_error_common = true;        // add σ̄_p to r95 (see above; false: σ_d alone)
  bool scale_by_misfit = true;         // multiply r95 by S (see above)
  double ambiguous_floor_probability = 0.9;  // below: flag kFloorAmbiguous
};

enum FixFlags : std::uint32_t {
  kFixNoMapAps = 1u << 0,        // no reading's BSSID is in the map: no fix (ok = false)
  kFixSingleAp = 1u << 1,        // one site heard: the posterior is a ring, the fix its mean
  kFixFloorAmbiguous = 1u << 2,  // the chosen floor's probability < ambiguous_floor_probability
  kFixUnknownFloor = 1u << 3,    // the map has no floor numbers
  // The readings disagree with the map at the fix beyond chance: χ² above its 99 % quantile
  // for ν (above). Where it is set often, the map is wrong there (an AP moved, a part of the
  // building no survey reached): the places to survey again.
  kFixMapMisfit = 1u << 4,
};

struct Fix {
  bool ok = false;
  double x_m = 0.0, y_m = 0.0;  // local frame, m (posterior mean)
  int floor = 0;
  bool has_floor = false;
  double r95_m = 0.0;              // calibrated 95 % radius about (x, y), m
  double area95_m2 = 0.0;          // area of the 95 % highest-posterior region, m²
  double floor_probability = 0.0;  // posterior probability of the chosen floor
  std::size_t used = 0;            // readings matched to map APs (on any floor) and used
  std::size_t sites = 0;           // distinct map sites heard (all, also beyond the cap)
  std::size_t unheard = 0;         // unheard sites used as negative information
  double map_sigma_m = 0.0;        // σ̄_p: the used APs' position σ, information-weighted, m
  double posterior_r95_m = 0.0;    // r_post: the posterior's own 95 % radius, m (≤ r95_m)
  double reduced_chi2 = 0.0;       // χ²/ν of the readings at the fix (≈ 1 where the map fits)
  std::uint32_t flags = 0;         // FixFlags
};

// Throws std::invalid_argument naming the rule when a setting is outside its range.
void Validate(const ScanSettings& settings);

// LocateScan with its working memory kept between calls: the readings, the likelihood terms of
// every candidate floor, the search's cells and the posterior summary's buffers live in the
// locator and are reused, sized at construction for the map and the settings' bounds, so a
// Locate allocates nothing once they have grown to the largest scan seen (in practice from the
// first call on: tests/position/scan_locator_alloc_test.cc). Settings are validated once, here.
// The map must outlive the locator. One locator per thread (Locate changes its buffers).
class ScanLocator {
 public:
  // Throws std::invalid_argument for invalid settings.
  explicit ScanLocator(const ApMap& map, const ScanSettings& settings = {});
  ~ScanLocator();
  ScanLocator(ScanLocator&&) noexcept;
  ScanLocator& operator=(ScanLocator&&) = delete;  // refers to its map
  ScanLocator(const ScanLocator&) = delete;
  ScanLocator& operator=(const ScanLocator&) = delete;

  // Never fails: a scan without map APs gives ok = false and kFixNoMapAps.
  Fix Locate(const Scan& scan);

  const ScanSettings& settings() const { return settings_; }
  const ApMap& map() const { return map_; }

 private:
  struct Workspace;
  const ApMap& map_;
  ScanSettings settings_;
  std::unique_ptr<Workspace> work_;
};

// The convenience form: a ScanLocator for this one call (its buffers are allocated and freed
// each time; callers that position many scans keep a ScanLocator). Never fails for valid
// settings; throws std::invalid_argument only for invalid settings.
Fix LocateScan(const ApMap& map, const Scan& scan, const ScanSettings& settings = {});

// The flag names ("single_ap|floor_ambiguous"), '|'-separated, for files and --json.
std::string FixFlagNames(std::uint32_t flags);

}  // namespace apmap::position
