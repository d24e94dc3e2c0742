// Locating every AP of a set of measurements (many phones, many walks: one input) with one of
// the methods, in parallel across APs (std::thread).
//
// Per BSSID: unusable measurements are removed and counted (hygiene.h); `_nomap` SSIDs are
// skipped; on multi-floor input the AP is estimated on the floor where it was heard strongest
// (ties: the floor with more measurements), using only that floor's measurements, and flagged
// multi_floor. An AP with too few measurements for its method gets the strongest-sample
// position and the fallback flag, as does an ill-conditioned joint fit.
//
// Methods:
//   thesis     the thesis grid (§9.3.2, §10.1.3): ring sum, C = −30 dBm, n = 3.75, σ = 5 + d/3 + e
//   loglik     the same rings fused as a product (sum of log-likelihoods)
//   joint      per-AP (x, y, C, n): profile grid + robust Ceres refinement (joint_estimator.h)
//   centroid, strongest, bbox   the baselines (baselines.h)
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/ap_result.h"
#include "apmap/locate/bssid_readings.h"
#include "apmap/locate/dual_band.h"
#include "apmap/locate/field_estimator.h"
#include "apmap/locate/grid_estimator.h"
#include "apmap/locate/hygiene.h"
#include "apmap/locate/joint_estimator.h"
#include "apmap/locate/method.h"

namespace apmap::locate {

struct LocateSettings {
  Method method = kDefaultMethod;
  GridEstimatorSettings grid;  // thesis and loglik (fusion is set from the method)
  JointSettings joint;
  FieldSettings field;  // field (its joint part uses `joint`)
  HygieneSettings hygiene;
  // Site prior (joint only): a first pass fits every AP alone; the median C of the APs whose
  // fit is well conditioned (per radio band, at least site_prior_min_aps of them) becomes a
  // prior C ~ N(median, site_c_prior_std_db²) for every AP of that band in a second pass.
  bool site_prior = true;
  int site_prior_min_aps = 5;
  double site_c_prior_std_db = 5.0;
  // Negative information (joint, when settings.joint.negative_information): the places scanned
  // are the miss_cell_m squares (per floor) where any BSSID was heard; a BSSID's misses are
  // those of them within the profile-grid margin where it was never heard, at most max_misses
  // of them, the nearest to its strongest reading.
  double miss_cell_m = 2.0;
  std::size_t max_misses = 100;
  // Joint: BSSIDs that are one physical AP (dual_band.h) get one shared position (one joint
  // fit with a (C, n) per BSSID, flag merged); when that fit is ill-conditioned each BSSID is
  // estimated on its own. The site prior's first pass fits every BSSID alone.
  DualBandSettings merge_bssids;
  int min_measurements = 3;  // grid / joint methods need at least this many, else fallback
  int threads = 0;           // 0: std::thread::hardware_concurrency()
  bool keep_grids = false;   // keep each AP's grid (for heatmaps)

  void Validate() const;  // throws std::invalid_argument
};

// The input grouped while it was read (bssid_readings.h; the CLI's path for large files): its
// readings move into the per-AP jobs, so the peak memory is about one copy of them, 48 bytes
// a reading. progress(done, total) is called from worker threads (serialised) as APs finish.
LocateSummary LocateAccessPoints(
    BssidReadings&& input, const LocateSettings& settings,
    const std::function<void(std::size_t, std::size_t)>& progress = {});
// The same from measurements held by the caller (grouped first; the same results).
LocateSummary LocateAccessPoints(
    std::span<const Measurement> measurements, const LocateSettings& settings,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

// One AP's readings (already filtered to one BSSID and floor) with the given method.
// misses: scanned places where it was never heard (joint only; see JointSettings).
ApResult LocateOne(std::span<const Reading> readings, const LocateSettings& settings,
                   std::span<const MissPoint> misses = {});
ApResult LocateOne(std::span<const Measurement> measurements, const LocateSettings& settings,
                   std::span<const MissPoint> misses = {});  // converted (reading.h)

}  // namespace apmap::locate
