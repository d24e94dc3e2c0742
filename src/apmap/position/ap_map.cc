#include "apmap/position/ap_map.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "apmap/core/statistics.h"

namespace apmap::position {
namespace {

// σ of a 2-D isotropic Gaussian whose 95 % disc has radius r95: r95² = −2 ln(0.05) σ².
constexpr double kR95PerSigma = 2.4477468306808161;

void Validate(const ApMapSettings& s) {
  if (!(s.default_r95_m > 0.0) || !std::isfinite(s.fallback_c_dbm) || !(s.fallback_n > 0.0) ||
      !(s.n_min > 0.0) || !(s.n_max > s.n_min) || s.min_fits < 1) {
    throw std::invalid_argument(
        "ApMapSettings: need default_r95_m > 0, finite fallback_c_dbm, fallback_n > 0, "
        "0 < n_min < n_max, min_fits >= 1");
  }
}

bool UsableFit(const MapAp& a, const ApMapSettings& s) {
  return std::isfinite(a.c_dbm) && std::isfinite(a.n) && a.n > s.n_min && a.n < s.n_max;
}

}  // namespace

ApMap::ApMap(std::vector<MapAp> aps, const ApMapSettings& settings) {
  Validate(settings);
  std::vector<double> cs, ns;
  for (const MapAp& a : aps) {
    if (UsableFit(a, settings)) {
      cs.push_back(a.c_dbm);
      ns.push_back(a.n);
    }
  }
  fitted_count_ = cs.size();
  const bool site_default = cs.size() >= settings.min_fits;
  default_c_dbm_ = site_default ? Quantile(cs, 0.5) : settings.fallback_c_dbm;
  default_n_ = site_default ? Quantile(ns, 0.5) : settings.fallback_n;

  std::map<std::tuple<double, double, bool, int>, std::size_t> site_of_place;
  for (MapAp& a : aps) {
    if (a.bssid.empty()) throw std::invalid_argument("ApMap: empty BSSID");
    if (!WithinLocalFrame(a.x_m, a.y_m)) {
      throw std::invalid_argument("ApMap: " + a.bssid + ": position beyond 100 km or not finite");
    }
    if (!std::isnan(a.r95_m) && !(a.r95_m > 0.0 && std::isfinite(a.r95_m))) {
      throw std::invalid_argument("ApMap: " + a.bssid + ": r95_m must be > 0");
    }
    if (!index_.emplace(a.bssid, aps_.size()).second) {
      throw std::invalid_argument("ApMap: duplicate BSSID " + a.bssid);
    }
    ResolvedAp r;
    r.x_m = a.x_m;
    r.y_m = a.y_m;
    r.floor = a.has_floor ? a.floor : 0;
    r.has_floor = a.has_floor;
    r.fitted = UsableFit(a, settings);
    r.c_dbm = r.fitted ? a.c_dbm : default_c_dbm_;
    r.n = r.fitted ? a.n : default_n_;
    r.sigma_pos_m = (std::isnan(a.r95_m) ? settings.default_r95_m : a.r95_m) / kR95PerSigma;
    const auto key = std::make_tuple(a.x_m, a.y_m, a.has_floor, r.floor);
    const auto [it, added] = site_of_place.emplace(key, site_members_.size());
    if (added) site_members_.emplace_back();
    r.site = it->second;
    site_members_[r.site].push_back(aps_.size());
    if (a.has_floor) floors_.push_back(a.floor);
    aps_.push_back(r);
    bssids_.push_back(std::move(a.bssid));
  }
  std::sort(floors_.begin(), floors_.end());
  floors_.erase(std::unique(floors_.begin(), floors_.end()), floors_.end());
}

std::optional<std::size_t> ApMap::Find(std::string_view bssid) const {
  const auto it = index_.find(bssid);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace apmap::position
