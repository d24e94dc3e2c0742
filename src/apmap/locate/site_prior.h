// The site prior on C (issue 7): APs of one site and band share hardware and walls, so the
// median C of the well-conditioned joint fits of a first pass, per radio band, is a prior
// C ~ N(median, σ²) for every AP of that band in a second pass.
#pragma once

#include <map>
#include <span>

#include "apmap/locate/ap_result.h"

namespace apmap::locate {

// Band (radio::RadioBand) → median C of results[k] that are joint fits, not fallbacks, with a
// finite C (results[k] came from an AP of median frequency freq_mhz[k]); bands with fewer than
// min_aps of them get none.
std::map<int, double> SitePathLossPriors(std::span<const ApResult> results,
                                         std::span<const double> freq_mhz, int min_aps);

}  // namespace apmap::locate
