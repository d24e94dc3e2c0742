// PDR + WiFi fusion: a particle filter over the walker's pose, moved by dead-reckoned steps
// and weighted by each WiFi scan's likelihood against the AP map (issue 10, part 3; thesis
// §11.2 proposes exactly this combination of its PDR and its AP map).
//
// State of particle j: position p_j (local frame, m), heading offset δ_j (rad: the PDR frame's
// heading error, gyro drift and the unknown start heading), step-length scale s_j (the step
// model's error for this walker) and, when the map has floor numbers, a floor index.
//
// Predict, on every PDR step (length l, heading α in the navigator's frame, counter-clockwise
// from north as nav/dead_reckoning.h):
//   δ_j ← δ_j + N(0, σ_δw²)            heading drift: a random walk per step
//   s_j ← clamp(s_j + N(0, σ_sw²))     step-length drift (pace changes)
//   l'  = l · s_j · (1 + N(0, σ_l²)),  α' = α + δ_j + N(0, σ_α²)   per-step white noise
//   p_j ← p_j + l' · (−sin α', cos α')
// The noise comes from the PDR error model: the thesis' fitted e(t, d) ≈ 0.11 d (§8.4) is what
// a constant heading error of ~0.1 rad or a step-scale error of ~10 % gives, so these are the
// spreads of δ and s at a known start (the start heading from two waypoints is itself that
// uncertain, issue 10: one 2.9 m first segment gave 44°); the random walks are small
// (0.5° and 0.5 % per step: ~10° and 10 % over a 400-step walk, the drift of the gyro after
// bias removal in docs/navigation.md); the white parts (15 % per step length, 0.08 rad per step
// heading: the spread of single steps) keep duplicated particles apart after resampling.
// A move that crosses a wall of the floor plan (wall_map.h) multiplies the weight by
// wall_crossing_weight (1e-3: all but kills it, but a cloud that must cross a wall missing from
// the plan, e.g. a door, survives; log weights, so nothing underflows). A floor change happens
// with floor_change_probability per step (to an adjacent floor of the map).
//
// Update, on every WiFi scan: log w_j += β · log L(scan | p_j + σ_m ξ_j, floor_j), with L the scan
// likelihood of position/scan_likelihood.h exactly as LocateScan uses it (same reading
// selection: one reading per BSSID, the max_heard_sites strongest sites, a site's BSSIDs
// averaged; negative information from the loudest unheard sites that could reach the cloud's
// box). A cached reading (Android repeats a sighting in later scans with its age; over half the
// MS ILC rows are such repeats) whose sighting time t − age was already used is skipped: the
// same measurement must not weight the cloud twice. Its AP still counts as heard. β ≤ 1 tempers the
// product over scans: consecutive scans 2–4 s apart see the same map errors, so they are not
// independent evidence (β = 1 treats them as if they were). How well the map is known where
// the scan is: the APs a scan hears share a common position error of about σ̄_p (the single-
// scan fix's map term, scan_locator.h), plus the model discrepancy σ_d, so the scan's
// likelihood is the independent-AP one convolved with N(0, σ_m² I), σ_m² = σ_d² + σ̄_p²: a scan
// from where the map is vague pulls the cloud less sharply, one from where it is well known as
// before, and distinct places stay distinct (a convolution, not a flattening). Each particle
// evaluates L at its position plus one draw of N(0, σ_m² I): an unbiased estimate of the
// convolved likelihood (the random-weight / pseudo-marginal particle filter: Beaumont 2003,
// Andrieu & Roberts 2009), one likelihood per particle as before (plus one single-scan fix per
// scan, for σ̄_p), all particles of a floor at once with LocateScan's vectorised kernel
// (scan_likelihood_batch.h). The two parts of the draw last differently. σ̄_p ξ_j, the map's
// error where the walker is, is the shared error of the APs it hears (a survey's drift moves a
// whole stretch of them together): consecutive scans see the same one, and a fresh draw per
// scan would average it away over a few scans — the persistent pull of a biased map region the
// blur is there to soften. So ξ_j is part of particle j's state, an AR(1) (Gauss–Markov)
// process over the distance walked: at each scan ξ ← ρ ξ + √(1 − ρ²) η, η ~ N(0, I),
// ρ = exp(−D / L) for the D metres walked since the last scan; L = map_error_length_m = 15 m,
// the distance after which the strongest APs a scan hears are others (enterprise APs stand
// 10–20 m apart, one per 100–400 m²); ξ goes with its particle through resampling. σ_d, the
// shadowing field, decorrelates over 1–5 m (Gudmundson 1991), less than the 3–5 m between
// scans: a fresh draw per scan. L = 0 draws both afresh at every scan (the filter
// before 2026-12-22; MS ILC numbers for both in docs/position.md). Resampling: systematic
// (Kitagawa 1996; Arulampalam et al. 2002), when the effective sample size 1 / Σ w_j² falls below
// resample_fraction · N.
//
// Relocalisation (the mixture form of sensor resetting: Lenser & Veloso 2000; Thrun et al.
// 2001, Probabilistic Robotics §8.3.5): the cloud can be wrong — a wrong mode chosen at an
// unknown start, a stretch of dead reckoning the model does not cover, a map region whose APs
// are misplaced. So the state is a mixture: with prior probability ε per scan the walker is
// anywhere on the floor (area A, the map APs' extent plus the search margin), else where the
// cloud says. The scan's evidence for each, with the same tempered likelihood L^β,
//   p_c = Σ_j w_j L^β(p_j)                     (the cloud's predictive likelihood)
//   p_u = (1/A) ∫ L^β(p) dp ≈ (1/A) mean_i L^β(q_i) / q(q_i)   (importance sampling from
//         M candidates q_i ~ N(fix, σ_g² I), the unknown start's proposal around LocateScan's fix)
// gives the posterior probability that the cloud is lost, P = ε p_u / ((1 − ε) p_c + ε p_u),
// and the exact posterior of the mixture: the cloud with weight 1 − P, the candidates (headings
// and scales as at an unknown start) with weight P; N particles are resampled from the N + M.
// When P < 1/N (the cloud explains the scan) nothing changes but the cost of the M
// likelihoods. ε = 0.01: about one scan in a hundred finds the cloud wrong; it enters only as
// log ε against the scans' log-evidence, so a factor of a few matters little (MS ILC: ε =
// 0.001 / 0.01 / 0.1 give unknown-start medians within 1 m of each other, docs/position.md).
// Only after an unknown start: there the cloud's mode was chosen by the first scan alone, and a
// wrong choice is the likely failure. After a known start the mode is the surveyed start's,
// and a scan that disagrees with the cloud is far more often a misplaced part of the map than a
// lost walker (MS ILC, ε = 0.01 after a known start: median 2.45 → 3.42 m, p90 5.2 → 14.6 m).
//
// Start: known (position, heading offset 0 with σ_δ0, scale 1 with σ_s0, position with σ_p0), or
// unknown (global localisation): at the first scan with a map AP, positions are drawn from
// q(p) = N(fix, σ_g² I) around LocateScan's fix, σ_g = max(σ_g,min, k · r95 / 2.448) with
// k = 2 (the single-scan r95 holds the truth 79 % of the time on the MS ILC walks,
// docs/position.md), and weighted by L(scan | p) / q(p) — importance sampling of the single-
// scan posterior, so the widened proposal costs particles, not correctness. The heading offset
// is uniform on (−π, π]: one scan says nothing about the walking direction and the navigator's
// frame is arbitrary without a start heading; the steps and scans that follow (and the walls)
// select it. With an absolute heading (magnetic north and the site's rotation) the frame is the
// map's, and δ starts as at a known start. Steps before that first scan move nothing (there is no
// cloud yet).
//
// Output after every step and scan: the weighted mean position, r95 = the weighted 95 %
// quantile of the particles' distances from that mean, the weighted-majority floor, the
// circular mean heading offset and the mean scale.
//
// Deterministic: one std::mt19937_64 seeded from settings.seed; the same inputs and seed give
// bit-identical output (on one build). After construction neither Predict nor Update allocates:
// Update's buffers, and those of the ScanLocator it keeps (for κ and the unknown start), are
// sized for the map at construction, and ApMap::Find builds no key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "apmap/position/ap_map.h"
#include "apmap/position/scan_likelihood_batch.h"
#include "apmap/position/scan_locator.h"
#include "apmap/position/wall_map.h"

namespace apmap::position {

struct ParticleFilterSettings {
  std::size_t particles = 2000;  // N, in [1, 10^6]
  std::uint64_t seed = 1;
  // Likelihood, reading selection and the unknown start's LocateScan. scan.scale_by_misfit has
  // no effect here: the filter's fixes are proposals and always unscaled (particle_filter.cc).
  ScanSettings scan;

  // Prediction (see above). Relative or rad per step; all ≥ 0.
  double step_length_sigma = 0.15;
  double step_heading_sigma_rad = 0.08;
  double heading_drift_sigma_rad = 0.0087;  // 0.5° per step
  double scale_drift_sigma = 0.005;
  double scale_min = 0.5, scale_max = 1.6;  // 0 < min ≤ 1 ≤ max: a step model off by > 2× is
                                            // not a scale error but a wrong step count
  double floor_change_probability = 0.0;    // per step, [0, 1]; 0: floors fixed at the start
  double wall_crossing_weight = 1e-3;       // (0, 1]

  // Known start.
  double start_position_sigma_m = 0.5;    // per axis, ≥ 0 (a surveyed waypoint)
  double start_heading_sigma_rad = 0.17;  // ≥ 0 (10°)
  double start_scale_sigma = 0.10;        // ≥ 0 (also for the unknown start)

  // Unknown start.
  double global_r95_factor = 2.0;   // k, ≥ 1
  double global_min_sigma_m = 5.0;  // σ_g,min, m, > 0

  // Update. β: scans come every 2–4 s (Android throttling; MS ILC logs), the map's errors
  // near a place are shared by every scan made there, and they decorrelate over the ~10–20 m
  // an AP misplaced by a dead-reckoned survey is off (docs/position.md), i.e. 7–15 s of
  // walking at 1.4 m/s: 3–5 scans carry the evidence of one, so β ≈ 1/5. The persistent map
  // error (map_error_length_m) models the same sharing for the blur's σ̄_p part; β was kept at
  // 1/5 beside it because 0.35 and 0.5 did worse on the MS ILC walks (measured with the whole
  // blur persistent, docs/position.md): consecutive scans seem to share more than that one
  // error (the rings' own misfit, the same unheard APs).
  double scan_exponent = 0.2;  // β in (0, 1]
  // Each scan's likelihood blurred by the map's common error there, σ_m (see above); false: not.
  bool map_blur = true;
  // L, m, ≥ 0: the distance walked over which the map's error at the walker decorrelates (see
  // above); 0: a fresh draw of it per scan.
  double map_error_length_m = 15.0;
  double resample_fraction = 0.5;  // in (0, 1]
  // Relocalisation after an unknown start (see above): ε, the prior probability per scan that
  // the cloud is wrong, in [0, 1) (0: off); M = relocalisation_fraction · N candidates per
  // scan, fraction in (0, 1].
  double relocalisation_probability = 0.01;
  double relocalisation_fraction = 0.1;

  void Validate() const;  // throws std::invalid_argument naming the rule
};

// One dead-reckoned step as the navigator reports it.
struct PdrStep {
  double t_s = 0.0;
  double length_m = 0.0;     // l, m (non-finite or ≤ 0: no move, the noise still applies)
  double heading_rad = 0.0;  // α, navigator frame, counter-clockwise from north
};

struct KnownStart {
  double x_m = 0.0, y_m = 0.0;
  int floor = 0;                    // used when the map has floors (else ignored)
  double heading_offset_rad = 0.0;  // mean δ: 0 when the navigator was started with the heading
};

struct FilterEstimate {
  bool initialised = false;  // false: unknown start, no scan with a map AP yet
  double t_s = 0.0;          // time of the latest step or scan
  double x_m = 0.0, y_m = 0.0;
  int floor = 0;
  bool has_floor = false;
  double r95_m = 0.0;
  double heading_offset_rad = 0.0;
  double step_scale = 1.0;
  double effective_fraction = 0.0;  // ESS / N
  double map_blur_m = 0.0;          // σ_m of the latest scan, m (0 without map_blur)
  std::int64_t steps = 0, scans = 0, resamples = 0;
  double lost_probability = 0.0;  // P of the latest scan (relocalisation), 0 when off
  // Scans whose relocalisation re-drew at least one particle from the candidates (the cloud
  // resampled from the N + M at P ≥ 1/N, and a candidate drawn; systematic resampling draws
  // ⌊N P⌋ or ⌈N P⌉ of them, so in practice every scan with P ≥ 1/N). Only after an unknown
  // start. Most such scans move few particles: the 18 MS ILC walks (unknown start, walls, the
  // map of all 18 tracks) had P ≥ 1/N at 135 of 255 scans, each of them re-drawing: 680
  // particles in all, about 5 of the N = 2000 per scan. Read by tests only; no command prints
  // it.
  std::int64_t relocalisations = 0;
};

class ParticleFilter {
 public:
  // The map (and walls, may be null) must outlive the filter. Throws std::invalid_argument for
  // invalid settings.
  ParticleFilter(const ApMap& map, const ParticleFilterSettings& settings,
                 const WallMap* walls = nullptr);

  // Restart from a known start (position spread σ_p0, heading offset spread σ_δ0).
  void StartKnown(const KnownStart& start);
  // Restart with an unknown start: the next scan with a map AP initialises the cloud.
  // heading_known: the navigator's heading is in the map's frame (an absolute heading with the
  // site's rotation, nav/orientation_tracker.h), so the heading offset starts as a known
  // start's, N(0, σ_δ0), instead of uniform on (−π, π].
  void StartUnknown(bool heading_known = false);

  void Predict(const PdrStep& step);  // never throws
  // Returns true when the scan was used (initialised or weighted the cloud). Never throws.
  bool Update(const Scan& scan);

  const FilterEstimate& estimate() const { return estimate_; }
  std::size_t size() const { return x_.size(); }
  const ParticleFilterSettings& settings() const { return settings_; }
  // Particle access (tests, plots).
  double particle_x_m(std::size_t j) const { return x_[j]; }
  double particle_y_m(std::size_t j) const { return y_[j]; }
  double particle_log_weight(std::size_t j) const { return log_w_[j]; }  // unnormalised

 private:
  struct Reading {
    std::size_t ap = 0;
    double rssi_dbm = 0.0, age_s = 0.0;
  };
  bool SelectReadings(const Scan& scan);
  void BuildTerms(double box_x0, double box_y0, double box_x1, double box_y1);
  // out[k] = log L(scan | eval_x_[k], eval_y_[k]) on floor index floors[k], k < count (the
  // terms of BuildTerms; ScanLikelihoodBatch, gathered per floor).
  void LogLikelihoods(std::span<const std::uint16_t> floors, std::size_t count,
                      std::span<double> out);
  bool InitialiseFromScan(const Scan& scan);
  // The relocalisation step; returns false when P < 1/N (the caller then weights the cloud).
  bool Relocalise(const Fix& fix);
  // Returns true when a candidate was drawn.
  bool ResampleWithCandidates(const Fix& fix);
  double GlobalSigma(const Fix& fix) const;  // σ_g of the unknown start's proposal
  std::size_t FloorIndexOf(const Fix& fix) const;
  void NormaliseAndMaybeResample();
  void Resample();
  void AdoptResampled();             // the tmp_ arrays become the particles, weights equal
  void DrawMapError(std::size_t j);  // particle j's map error from its prior (persistent only)
  void AdvanceMapError();            // the AR(1) over the distance walked since the last scan
  // eval_x_/eval_y_[0, count): the positions plus the scan's blur (the map's shared error
  // σ̄_p · (ex, ey) and a fresh σ_d draw; with L = 0 one fresh draw of both).
  void BlurredPositions(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& ex, const std::vector<double>& ey,
                        std::size_t count, const Fix& fix);
  void ComputeEstimate();
  int FloorNumber(std::size_t floor_index) const;

  const ApMap& map_;
  ParticleFilterSettings settings_;
  const WallMap* walls_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  bool initialised_ = false;
  bool unknown_heading_known_ = false;
  bool start_known_ = false;
  std::vector<int> map_floors_;  // the map's floors (empty: none)

  // Particles, structure of arrays.
  std::vector<double> x_, y_, offset_, scale_, log_w_;
  std::vector<double> map_ex_, map_ey_;  // the map's error at each particle, in units of σ̄_p
  double walked_since_scan_m_ = 0.0;     // Σ of the steps' lengths since the last scan
  std::vector<std::uint16_t> floor_;
  // Resampling and estimate buffers.
  std::vector<double> tmp_x_, tmp_y_, tmp_offset_, tmp_scale_, weight_, tmp_map_ex_, tmp_map_ey_;
  std::vector<std::uint16_t> tmp_floor_;
  std::vector<double> scan_log_l_;  // β log L of each particle for the current scan
  // Relocalisation candidates (M of them) and the floor's prior area A.
  std::vector<double> cand_x_, cand_y_, cand_log_v_, cand_ex_, cand_ey_;
  double prior_area_m2_ = 1.0;
  std::vector<std::pair<double, double>> distance_weight_;
  std::vector<double> floor_votes_;
  // Per-scan buffers: the readings used and the terms per candidate floor.
  std::vector<Reading> readings_;
  std::vector<std::int64_t> ap_stamp_;  // per map AP: stamp_ when heard in this scan
  std::vector<std::size_t> ap_slot_;    // its index in readings_
  std::vector<std::size_t> repeated_aps_;
  std::vector<double> last_sighting_s_;  // per map AP: sighting time (t − age) last used
  std::vector<std::int64_t> site_stamp_;
  std::vector<int> heard_per_site_;
  std::int64_t stamp_ = 0;
  std::vector<std::vector<RingTerm>> heard_terms_, unheard_terms_;  // per floor index
  std::vector<std::pair<double, RingTerm>> candidates_;
  ScanLikelihoodModel model_;
  ScanLikelihoodBatch batch_;
  ScanLocator locator_;
  // Positions to evaluate (jittered particles or candidates), their floors and values, and the
  // per-floor gather buffers of LogLikelihoods.
  std::vector<double> eval_x_, eval_y_, eval_ll_, gather_x_, gather_y_, gather_ll_;
  std::vector<std::uint16_t> eval_floor_;
  std::vector<std::size_t> gather_index_;
  FilterEstimate estimate_;
};

}  // namespace apmap::position
