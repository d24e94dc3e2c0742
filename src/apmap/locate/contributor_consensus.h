// Poisoning guard for pooled crowdsourced measurements (issue 11, Privacy: "submissions from
// one contributor that disagree with everyone else's are down-weighted"). Pure: measurements
// and who sent them in, which readings to keep out; the server's worker calls it before
// LocateAccessPoints (docs/server.md, "Poisoning").
//
// Per AP — one BSSID on one floor, as LocateAccessPoints groups them — the voters are the
// contributors with at least min_readings usable readings of it whose readings alone give a
// model fit (not a fallback to where the phone walked) with a finite 95 % radius:
//   p_c   the AP position from voter c's readings alone (LocateOne with the caller's settings,
//         the estimator the map itself uses), r_c its 95 % radius;
//   q_c   the consensus of the others: the geometric median of the other voters' p_k — one
//         vote per contributor however many readings each sent, so volume buys a poisoner
//         nothing, and no minority can drag it (breakdown point 1/2); r_q the median of their
//         r_k (the median's own error is smaller than that: conservative);
//   d_c   = |p_c − q_c|.
// For an honest c, p_c and q_c are two independent estimates of one point, so d_c's 95 %
// radius is sqrt(r_c² + r_q²), and its 99.9 % radius 1.52 times that (a 2-D Gaussian's
// radius at probability P is σ·sqrt(−2 ln(1 − P)): 3.72σ / 2.45σ). The 95 % radii do not
// carry what differs between phones (each phone's dead-reckoning drift shifts all of its
// readings), so a robust scale of the disagreement the voters actually show is added:
//   T_c = sqrt((k · 1.4826 · MAD(d))² + (1.52 · sqrt(r_c² + r_q²))²),
// MAD over the current voters' d, 1.4826 making it a standard deviation for Gaussian data,
// k = 3 (Hampel's identifier, Hampel 1974). The voter with the largest d_c / T_c above 1 is
// outvoted: its readings of that AP get weight 0 — they are left out, since the default
// estimator has no per-reading weights and a reading placed 30 m off is not better at a
// lower weight. The test then runs again on the remaining voters, as long as at least
// min_contributors of them remain and the outvoted stay fewer than half of all voters (a
// majority is needed to outvote anyone). An AP with fewer voters is left as it is here.
//
// Then per contributor, across the APs: a phone's readings share its position error (a wrong
// start or a drifting heading shifts its whole track; a poisoner shifts whatever it likes), so
// one outvoted on at least half of the APs it voted on, and on at least min_outvoted_aps of
// them, is systematically off and is left out on every AP — also on those where one phone's
// estimate is too uncertain to show a shift (APs outside the walked area: a single phone's
// 95 % radius there is 20-60 m on the simulated office, tests/locate; a phone shifted 30 m is
// outvoted on the other half). An honest phone was outvoted on no AP of 5 simulated surveys
// (largest d/T 0.67), so half is far from what honesty produces. A phone outvoted on fewer
// APs keeps its readings everywhere else.
//
// When nobody disagrees nothing is left out, so the map is `apmap locate`'s on the same rows,
// and a site surveyed by one or two phones is always mapped exactly as `apmap locate` maps it.
//
// Limits: a contributor below min_readings for an AP is neither tested nor counted, so its
// few readings stay; contributors are what the caller says (one API key each on the server):
// several keys in one hand are several votes. Readings the estimators do not use (unusable,
// `_nomap`) are kept as they are.
//
// Deterministic: voters in contributor-id order, each AP its own work item (any thread count
// gives the same answer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/ap_locator.h"

namespace apmap::locate {

struct ConsensusSettings {
  int min_contributors = 3;    // voters an AP needs before anyone is tested, ≥ 3 (two cannot
                               // tell which of them is off)
  int min_readings = 10;       // usable readings of the AP a contributor needs to vote, ≥ 1;
                               // one walk past an AP at a scan every 1.5 s gives tens
  double mad_k = 3.0;          // k above (Hampel), ≥ 0
  double radius_scale = 1.52;  // 95 % → 99.9 % radius of a 2-D Gaussian, ≥ 1
  int min_outvoted_aps = 3;    // APs a contributor must be outvoted on (and on at least half
                               // of those it voted on) to be left out on every AP, ≥ 1

  void Validate() const;  // throws std::invalid_argument
};

struct OutvotedContributor {
  std::int64_t contributor_id = 0;
  std::size_t readings = 0;  // its readings of the AP, all left out
  double distance_m = 0.0;   // d_c: its own estimate to the others' consensus (NaN: no vote)
  double threshold_m = 0.0;  // T_c at the round it was outvoted (NaN: left out site-wide)
  bool site_wide = false;    // left out because it was outvoted on most APs, not on this one
};

struct OutvotedAp {
  std::string bssid;
  int floor = 0;
  bool has_floor = false;
  std::size_t voters = 0;                     // 0 when the AP was not checked
  std::vector<OutvotedContributor> outvoted;  // in the order they were outvoted, then site-wide
};

struct ConsensusResult {
  std::vector<unsigned char> keep;  // per input measurement: 1 keep, 0 left out
  std::vector<OutvotedAp> aps;      // APs with an outvoted contributor, by BSSID then floor
  std::size_t aps_checked = 0;      // APs with at least min_contributors voters
  std::size_t readings_left_out = 0;
  std::vector<std::int64_t> left_out_site_wide;  // contributors left out on every AP (sorted)
  // The largest d_c / T_c of a voter that was not outvoted (in the last round it was tested):
  // how close the honest ones came to the threshold (0 without a checked AP).
  double largest_kept_ratio = 0.0;
};

// contributor_ids[k] is who sent measurements[k] (same length, else std::invalid_argument).
// locate: the estimator of each voter's own fit (locate.threads: APs in parallel).
ConsensusResult CheckContributorConsensus(std::span<const Measurement> measurements,
                                          std::span<const std::int64_t> contributor_ids,
                                          const LocateSettings& locate,
                                          const ConsensusSettings& settings = {});

// The measurements whose keep flag is 1, in their order.
std::vector<Measurement> KeptMeasurements(std::span<const Measurement> measurements,
                                          std::span<const unsigned char> keep);

// Marks the located APs of an OutvotedAp with the outvoted flag and a note ("readings of 1
// contributor left out: 31 m from the other 3 contributors' estimate", or "...: it disagreed
// with the others on most APs"); contributor ids are not named (readers see the map).
void MarkOutvoted(std::vector<ApResult>& aps, const std::vector<OutvotedAp>& outvoted);

}  // namespace apmap::locate
