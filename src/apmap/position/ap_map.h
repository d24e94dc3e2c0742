// The AP map a phone is positioned with (issue 10): per BSSID the AP's estimated position, the
// radius r95 of its 95 % position region and, where the estimator gave them, its fitted
// log-distance parameters (C, n) of thesis §9.1.2, R = C − 10 n log10 d. It is what
// `apmap locate` writes (aps.csv; formats/aps/ap_map_file.h turns the file into an ApMap).
//
// Construction resolves what the file leaves open, once:
// * (C, n) missing, non-finite or n outside [n_min, n_max] (a fit that ended on a bound): the
//   map's own median of the usable fits (C is a property of the transmitters of one site and n
//   of the building, so the site median is the best guess without data; §11.1.2), or the
//   thesis' C = −30 dBm, n = 3.75 (§10.1.3) when fewer than min_fits APs were fitted. Such an
//   AP is marked `fitted = false`; the likelihood widens its rings by the spread of C.
// * r95 missing: default_r95_m. The position standard deviation of a 2-D isotropic Gaussian
//   with that 95 % radius is σ = r95 / √(−2 ln 0.05) = r95 / 2.448.
// * Sites: BSSIDs with exactly the same position and floor (the radios and virtual BSSIDs of
//   one physical AP, which `locate` places together) form one site, because their readings
//   share one propagation path and must not count as independent evidence.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "apmap/core/local_frame.h"
#include "apmap/core/no_value.h"

namespace apmap::position {

// One row of the map as read.
struct MapAp {
  std::string bssid;  // lower-case ':' form (the key scans are matched with)
  double x_m = 0.0,
         y_m = 0.0;  // local frame, m; |x|, |y| ≤ kMaxLocalCoordinateM (core/local_frame.h)
  int floor = 0;
  bool has_floor = false;   // false: on every floor (a map without floor numbers)
  double r95_m = kNoValue;  // 95 % position radius, m, > 0; NaN: unknown
  double c_dbm = kNoValue;  // fitted RSSI at 1 m, dBm; NaN: not fitted
  double n = kNoValue;      // fitted path-loss exponent; NaN: not fitted
};

struct ApMapSettings {
  double default_r95_m = 15.0;    // r95 of an AP without one, m, > 0 (a baseline's typical error,
                                  // docs/accuracy.md: centroid p90 on the real sets ≈ 10–20 m)
  double fallback_c_dbm = -30.0;  // thesis §10.1.3, used when the map has < min_fits fits
  double fallback_n = 3.75;
  double n_min = 1.5, n_max = 6.0;  // the fitters' bounds: a value on/outside them is not a fit
  std::size_t min_fits = 5;         // fits needed for the map's median to be the default, ≥ 1
};

// A map AP with everything resolved, in the form the likelihood reads.
struct ResolvedAp {
  double x_m = 0.0, y_m = 0.0;
  int floor = 0;
  bool has_floor = false;
  double c_dbm = 0.0, n = 0.0;
  double sigma_pos_m = 0.0;  // position standard deviation per axis, m
  bool fitted = false;       // (C, n) are this AP's own
  std::size_t site = 0;      // index of its site (same position and floor)
};

class ApMap {
 public:
  // Throws std::invalid_argument for a position beyond kMaxLocalCoordinateM (or non-finite), an
  // empty or duplicate BSSID, a non-positive r95 or invalid settings.
  explicit ApMap(std::vector<MapAp> aps, const ApMapSettings& settings = {});

  std::size_t size() const { return aps_.size(); }
  const ResolvedAp& ap(std::size_t index) const { return aps_[index]; }
  const std::string& bssid(std::size_t index) const { return bssids_[index]; }
  // Never allocates (heterogeneous lookup: no key string is built).
  std::optional<std::size_t> Find(std::string_view bssid) const;

  std::size_t site_count() const { return site_members_.size(); }
  const std::vector<std::size_t>& site_members(std::size_t site) const {
    return site_members_[site];
  }
  // Distinct floor numbers of the APs that have one, ascending; empty when none has.
  const std::vector<int>& floors() const { return floors_; }

  double default_c_dbm() const { return default_c_dbm_; }
  double default_n() const { return default_n_; }
  std::size_t fitted_count() const { return fitted_count_; }

 private:
  std::vector<ResolvedAp> aps_;
  std::vector<std::string> bssids_;
  // Transparent hash and equality: Find(string_view) looks up without building a std::string.
  struct KeyHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view key) const noexcept {
      return std::hash<std::string_view>{}(key);
    }
  };
  std::unordered_map<std::string, std::size_t, KeyHash, std::equal_to<>> index_;
  std::vector<std::vector<std::size_t>> site_members_;
  std::vector<int> floors_;
  double default_c_dbm_ = 0.0, default_n_ = 0.0;
  std::size_t fitted_count_ = 0;
};

}  // namespace apmap::position
