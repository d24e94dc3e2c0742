#include "apmap/locate/site_prior.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "apmap/locate/hygiene.h"
#include "apmap/radio/band.h"

namespace apmap::locate {

std::map<int, double> SitePathLossPriors(std::span<const ApResult> results,
                                         std::span<const double> freq_mhz, int min_aps) {
  std::map<int, std::vector<double>> c_by_band;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const ApResult& r = results[k];
    if (r.method != Method::kJoint || (r.flags & kFlagFallback) != 0 || !std::isfinite(r.c_dbm))
      continue;
    c_by_band[radio::RadioBand(freq_mhz[k])].push_back(r.c_dbm);
  }
  std::map<int, double> priors;
  for (auto& [band, cs] : c_by_band) {
    if (static_cast<int>(cs.size()) < min_aps) continue;
    std::sort(cs.begin(), cs.end());
    const std::size_t h = cs.size() / 2;
    priors[band] = cs.size() % 2 == 1 ? cs[h] : 0.5 * (cs[h - 1] + cs[h]);
  }
  return priors;
}

}  // namespace apmap::locate
