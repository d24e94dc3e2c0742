// WiFi fingerprinting by k nearest neighbours, the baseline positioning method of indoor
// localisation (RADAR: Bahl & Padmanabhan 2000; the cosine variant: Han et al., the reference
// of issue 10): a database of scans taken at known places; a new scan is placed at the mean
// of the k database places whose scans are most similar to it.
//
// Similarity: each scan is a vector over all BSSIDs, v_b = R_b − R_miss for the heard ones and
// 0 for the rest (R_miss = −100 dBm, below every phone's sensitivity), and two scans are
// compared by the cosine of the angle between their vectors, u·v / (|u| |v|): the shape of the
// RSSI profile, not its level (two phones of different gain agree), and not how many APs each
// lists — the Euclidean distance over the same vectors is dominated by that (issue 10: 68.5 m
// against 22.3 m). Ties in similarity keep the database order (deterministic).
//
// It is a baseline for `apmap eval-position --wifi-only --knn K`, not a positioning method of
// apmap's: it needs scans at known places (a survey with ground truth) where the AP map needs
// only dead-reckoned walks, and it cannot place a scan away from the database's places. It has
// no 95 % radius (Fix::r95_m is NaN: its scatter of neighbours is not a calibrated one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "apmap/position/scan_locator.h"

namespace apmap::position {

struct KnnSettings {
  std::size_t k = 7;          // neighbours averaged (issue 10's reference: 7)
  double missing_dbm = -100;  // R_miss: the level of a BSSID a scan did not hear

  void Validate() const;  // throws std::invalid_argument: k ≥ 1, missing_dbm finite
};

class FingerprintKnn {
 public:
  explicit FingerprintKnn(KnnSettings settings = {});

  // A scan taken at (x, y) (local frame, m), with a tag Locate can leave out (e.g. the walk it
  // comes from: one database for a leave-one-walk-out evaluation). Readings of one BSSID
  // repeated in a scan: the strongest counts. Readings at or below missing_dbm count as not
  // heard.
  void Add(const Scan& scan, double x_m, double y_m, std::size_t tag = 0);
  std::size_t size() const { return places_.size(); }

  // The mean of the k most similar places (fewer when the database is smaller; a database
  // scan sharing no BSSID with the scan is never a neighbour). Not ok when none shares one.
  // skip_tag: the places added with that tag are left out, neighbours and Fix::used (the scan's
  // BSSIDs some other place heard) as if they had never been added.
  Fix Locate(const Scan& scan, std::optional<std::size_t> skip_tag = std::nullopt) const;

 private:
  struct Place {
    double x_m = 0.0, y_m = 0.0;
    double norm = 0.0;                                    // |v|
    std::vector<std::pair<std::uint32_t, double>> level;  // (BSSID index, v_b > 0), sorted
    std::size_t tag = 0;
  };
  // The tags of the places that heard a BSSID, as far as Locate's skip_tag needs them: the
  // first one, and whether another one did too.
  struct HeardBy {
    std::size_t first_tag = 0;
    bool other_tags = false;
  };
  KnnSettings settings_;
  std::unordered_map<std::string, std::uint32_t> index_;
  std::vector<HeardBy> heard_by_;  // per BSSID index
  std::vector<Place> places_;
};

}  // namespace apmap::position
