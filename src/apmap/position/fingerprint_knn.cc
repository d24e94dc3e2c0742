#include "apmap/position/fingerprint_knn.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string_view>

namespace apmap::position {
namespace {

// v_b = R_b − R_miss of every BSSID heard above R_miss, the strongest reading of a repeated one.
std::map<std::string_view, double> Levels(const Scan& scan, double missing_dbm) {
  std::map<std::string_view, double> levels;
  for (const WifiObservation& o : scan.observations) {
    const double v = o.rssi_dbm - missing_dbm;
    if (!(v > 0.0)) continue;
    auto [it, added] = levels.try_emplace(o.bssid, v);
    if (!added) it->second = std::max(it->second, v);
  }
  return levels;
}

double Dot(const std::vector<std::pair<std::uint32_t, double>>& a,
           const std::vector<std::pair<std::uint32_t, double>>& b) {
  double dot = 0.0;
  auto i = a.begin(), j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->first < j->first) {
      ++i;
    } else if (j->first < i->first) {
      ++j;
    } else {
      dot += (i++)->second * (j++)->second;
    }
  }
  return dot;
}

}  // namespace

void KnnSettings::Validate() const {
  if (k < 1) throw std::invalid_argument("knn: k must be at least 1");
  if (!std::isfinite(missing_dbm)) throw std::invalid_argument("knn: missing_dbm must be finite");
}

FingerprintKnn::FingerprintKnn(KnnSettings settings) : settings_(settings) { settings_.Validate(); }

void FingerprintKnn::Add(const Scan& scan, double x_m, double y_m, std::size_t tag) {
  Place p{x_m, y_m, 0.0, {}, tag};
  for (const auto& [bssid, v] : Levels(scan, settings_.missing_dbm)) {
    const auto next = static_cast<std::uint32_t>(index_.size());
    const auto [it, added] = index_.try_emplace(std::string(bssid), next);
    if (added) {
      heard_by_.push_back({tag, false});
    } else if (heard_by_[it->second].first_tag != tag) {
      heard_by_[it->second].other_tags = true;
    }
    p.level.emplace_back(it->second, v);
    p.norm += v * v;
  }
  std::sort(p.level.begin(), p.level.end());
  p.norm = std::sqrt(p.norm);
  places_.push_back(std::move(p));
}

Fix FingerprintKnn::Locate(const Scan& scan, std::optional<std::size_t> skip_tag) const {
  Fix fix;
  fix.r95_m = std::numeric_limits<double>::quiet_NaN();
  fix.area95_m2 = fix.r95_m;
  std::vector<std::pair<std::uint32_t, double>> u;
  double norm_u = 0.0;
  for (const auto& [bssid, v] : Levels(scan, settings_.missing_dbm)) {
    norm_u += v * v;  // a BSSID no place heard lowers every similarity alike
    const auto it = index_.find(std::string(bssid));
    if (it == index_.end()) continue;
    const HeardBy& heard = heard_by_[it->second];
    if (skip_tag && heard.first_tag == *skip_tag && !heard.other_tags) continue;  // only skipped
    u.emplace_back(it->second, v);
  }
  std::sort(u.begin(), u.end());
  norm_u = std::sqrt(norm_u);
  fix.used = u.size();
  std::vector<std::pair<double, std::size_t>> similar;  // (−cosine, place): ascending = best
  for (std::size_t j = 0; j < places_.size(); ++j) {
    if (skip_tag && places_[j].tag == *skip_tag) continue;
    const double dot = Dot(u, places_[j].level);
    if (dot > 0.0) similar.emplace_back(-dot / (norm_u * places_[j].norm), j);
  }
  if (similar.empty()) return fix;
  const std::size_t k = std::min(settings_.k, similar.size());
  std::partial_sort(similar.begin(), similar.begin() + static_cast<std::ptrdiff_t>(k),
                    similar.end());
  for (std::size_t i = 0; i < k; ++i) {
    fix.x_m += places_[similar[i].second].x_m / static_cast<double>(k);
    fix.y_m += places_[similar[i].second].y_m / static_cast<double>(k);
  }
  fix.ok = true;
  return fix;
}

}  // namespace apmap::position
