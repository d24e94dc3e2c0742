#include "apmap/locate/contributor_consensus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include "apmap/core/parallel_for.h"
#include "apmap/locate/geometric_median.h"
#include "apmap/locate/hygiene.h"

namespace apmap::locate {
namespace {

// MAD → standard deviation for Gaussian data: 1 / Φ⁻¹(3/4).
constexpr double kMadToSigma = 1.4826;

struct GroupKey {
  std::string bssid;
  bool has_floor = false;
  int floor = 0;
  bool operator<(const GroupKey& o) const {
    return std::tie(bssid, has_floor, floor) < std::tie(o.bssid, o.has_floor, o.floor);
  }
};

// One AP: its readings' indices by contributor (ascending id).
struct Group {
  GroupKey key;
  std::map<std::int64_t, std::vector<std::size_t>> by_contributor;
};

struct Voter {
  std::int64_t contributor_id = 0;
  Point2 p;
  double r95_m = 0.0;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

struct GroupOutcome {
  OutvotedAp ap;
  std::vector<std::int64_t> voter_ids;  // ascending
  std::vector<double> distance_m;       // each voter's d in the last round it was tested
  std::vector<double> ratio;            // ... and its d / T
};

// The outvoting rounds of one AP (see the header).
GroupOutcome CheckGroup(const Group& g, std::span<const Measurement> measurements,
                        const LocateSettings& locate, const ConsensusSettings& s) {
  GroupOutcome outcome;
  OutvotedAp& out = outcome.ap;
  out.bssid = g.key.bssid;
  out.has_floor = g.key.has_floor;
  out.floor = g.key.floor;
  std::vector<Voter> voters;
  std::vector<Measurement> own;
  for (const auto& [id, rows] : g.by_contributor) {
    if (static_cast<int>(rows.size()) < s.min_readings) continue;
    own.clear();
    for (std::size_t k : rows) own.push_back(measurements[k]);
    const ApResult r = LocateOne(own, locate);
    if (!r.has_position || (r.flags & kFlagFallback) != 0 || !std::isfinite(r.r95_m)) continue;
    voters.push_back({id, {r.x_m, r.y_m}, r.r95_m});
  }
  out.voters = voters.size();
  for (const Voter& v : voters) outcome.voter_ids.push_back(v.contributor_id);
  outcome.distance_m.assign(voters.size(), std::numeric_limits<double>::quiet_NaN());
  outcome.ratio.assign(voters.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<bool> outvoted(voters.size(), false);
  std::size_t n_outvoted = 0;
  for (;;) {
    const std::size_t active = voters.size() - n_outvoted;
    // Enough voters to tell who is off, and a majority left after one more is outvoted.
    if (static_cast<int>(active) < s.min_contributors || 2 * (n_outvoted + 1) >= voters.size()) {
      break;
    }
    std::vector<double> d(voters.size(), 0.0), r_pair(voters.size(), 0.0);
    std::vector<double> active_d;
    for (std::size_t c = 0; c < voters.size(); ++c) {
      if (outvoted[c]) continue;
      std::vector<Point2> others;
      std::vector<double> other_r;
      for (std::size_t k = 0; k < voters.size(); ++k) {
        if (k == c || outvoted[k]) continue;
        others.push_back(voters[k].p);
        other_r.push_back(voters[k].r95_m);
      }
      const Point2 q = GeometricMedian(others);
      d[c] = std::hypot(voters[c].p.x_m - q.x_m, voters[c].p.y_m - q.y_m);
      outcome.distance_m[c] = d[c];
      const double r_q = Median(other_r);
      r_pair[c] = std::hypot(voters[c].r95_m, r_q);
      active_d.push_back(d[c]);
    }
    const double median_d = Median(active_d);
    std::vector<double> deviations;
    for (double v : active_d) deviations.push_back(std::abs(v - median_d));
    const double robust_m = s.mad_k * kMadToSigma * Median(deviations);
    std::size_t worst = voters.size();
    double worst_ratio = 1.0, worst_threshold = 0.0;
    for (std::size_t c = 0; c < voters.size(); ++c) {
      if (outvoted[c]) continue;
      const double threshold = std::hypot(robust_m, s.radius_scale * r_pair[c]);
      const double ratio = threshold > 0.0 ? d[c] / threshold : 0.0;
      outcome.ratio[c] = ratio;
      if (ratio > worst_ratio) {  // strict: ties keep the lower contributor id
        worst = c;
        worst_ratio = ratio;
        worst_threshold = threshold;
      }
    }
    if (worst == voters.size()) break;
    outvoted[worst] = true;
    outcome.ratio[worst] = std::numeric_limits<double>::quiet_NaN();  // not kept
    ++n_outvoted;
    out.outvoted.push_back({voters[worst].contributor_id,
                            g.by_contributor.at(voters[worst].contributor_id).size(), d[worst],
                            worst_threshold});
  }
  return outcome;
}

}  // namespace

void ConsensusSettings::Validate() const {
  if (min_contributors < 3 || min_readings < 1 || min_outvoted_aps < 1 || !(mad_k >= 0.0) ||
      !(radius_scale >= 1.0) || !std::isfinite(mad_k) || !std::isfinite(radius_scale)) {
    throw std::invalid_argument(
        "consensus: min_contributors >= 3, min_readings >= 1, min_outvoted_aps >= 1, finite "
        "mad_k >= 0 and radius_scale >= 1 required");
  }
}

ConsensusResult CheckContributorConsensus(std::span<const Measurement> measurements,
                                          std::span<const std::int64_t> contributor_ids,
                                          const LocateSettings& locate,
                                          const ConsensusSettings& settings) {
  settings.Validate();
  locate.Validate();
  if (contributor_ids.size() != measurements.size()) {
    throw std::invalid_argument("consensus: one contributor id per measurement required");
  }
  ConsensusResult result;
  result.keep.assign(measurements.size(), 1);
  std::map<GroupKey, Group> groups;
  for (std::size_t k = 0; k < measurements.size(); ++k) {
    const Measurement& m = measurements[k];
    if (!IsUsableMeasurement(m) || (locate.hygiene.skip_nomap && IsNomapSsid(m.ssid))) continue;
    GroupKey key{m.bssid, m.has_floor, m.has_floor ? m.floor : 0};
    Group& g = groups[key];
    if (g.key.bssid.empty()) g.key = key;
    g.by_contributor[contributor_ids[k]].push_back(k);
  }
  // Only APs that can have min_contributors voters are worth the per-contributor fits.
  std::vector<const Group*> work;
  for (const auto& [key, g] : groups) {
    std::size_t candidates = 0;
    for (const auto& [id, rows] : g.by_contributor) {
      candidates += static_cast<int>(rows.size()) >= settings.min_readings ? 1 : 0;
    }
    if (static_cast<int>(candidates) >= settings.min_contributors) work.push_back(&g);
  }
  LocateSettings one = locate;
  one.keep_grids = false;
  std::vector<GroupOutcome> checked(work.size());
  const int threads = locate.threads > 0
                          ? locate.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ParallelFor(work.size(), threads, [&](std::size_t i) {
    checked[i] = CheckGroup(*work[i], measurements, one, settings);
  });
  // Per contributor: APs voted on and outvoted on.
  std::map<std::int64_t, std::pair<int, int>> tally;  // id → (voted, outvoted)
  for (const GroupOutcome& o : checked) {
    if (static_cast<int>(o.ap.voters) < settings.min_contributors) continue;
    ++result.aps_checked;
    for (std::int64_t id : o.voter_ids) ++tally[id].first;
    for (double ratio : o.ratio) {
      if (std::isfinite(ratio))
        result.largest_kept_ratio = std::max(result.largest_kept_ratio, ratio);
    }
    for (const OutvotedContributor& c : o.ap.outvoted) ++tally[c.contributor_id].second;
  }
  for (const auto& [id, counts] : tally) {
    if (counts.second >= settings.min_outvoted_aps && 2 * counts.second >= counts.first) {
      result.left_out_site_wide.push_back(id);
    }
  }
  const auto site_wide = [&](std::int64_t id) {
    return std::binary_search(result.left_out_site_wide.begin(), result.left_out_site_wide.end(),
                              id);
  };
  // Every AP (checked or not) in BSSID-floor order: what each outvoted contributor loses.
  std::map<const Group*, const GroupOutcome*> outcome_of;
  for (std::size_t i = 0; i < work.size(); ++i) outcome_of[work[i]] = &checked[i];
  for (const auto& [key, g] : groups) {
    OutvotedAp ap;
    if (auto it = outcome_of.find(&g); it != outcome_of.end()) {
      ap = it->second->ap;
      for (std::size_t v = 0; v < it->second->voter_ids.size(); ++v) {
        const std::int64_t id = it->second->voter_ids[v];
        const bool already = std::any_of(ap.outvoted.begin(), ap.outvoted.end(),
                                         [&](const auto& c) { return c.contributor_id == id; });
        if (already || !site_wide(id)) continue;
        ap.outvoted.push_back({id, g.by_contributor.at(id).size(), it->second->distance_m[v],
                               std::numeric_limits<double>::quiet_NaN(), true});
      }
    } else {
      ap.bssid = key.bssid;
      ap.has_floor = key.has_floor;
      ap.floor = key.floor;
    }
    for (const auto& [id, rows] : g.by_contributor) {  // site-wide ones that did not vote here
      const std::int64_t contributor =
          id;  // a lambda cannot capture a structured binding (clang 14)
      const bool already = std::any_of(ap.outvoted.begin(), ap.outvoted.end(), [&](const auto& c) {
        return c.contributor_id == contributor;
      });
      if (already || !site_wide(id)) continue;
      ap.outvoted.push_back({id, rows.size(), std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN(), true});
    }
    if (ap.outvoted.empty()) continue;
    for (const OutvotedContributor& c : ap.outvoted) {
      for (std::size_t k : g.by_contributor.at(c.contributor_id)) {
        result.keep[k] = 0;
        ++result.readings_left_out;
      }
    }
    result.aps.push_back(std::move(ap));
  }
  return result;
}

std::vector<Measurement> KeptMeasurements(std::span<const Measurement> measurements,
                                          std::span<const unsigned char> keep) {
  if (keep.size() != measurements.size()) {
    throw std::invalid_argument("KeptMeasurements: one keep flag per measurement required");
  }
  std::vector<Measurement> out;
  out.reserve(measurements.size());
  for (std::size_t k = 0; k < measurements.size(); ++k) {
    if (keep[k] != 0) out.push_back(measurements[k]);
  }
  return out;
}

void MarkOutvoted(std::vector<ApResult>& aps, const std::vector<OutvotedAp>& outvoted) {
  for (const OutvotedAp& o : outvoted) {
    for (ApResult& r : aps) {
      if (r.bssid != o.bssid) continue;
      if (r.has_floor != o.has_floor || (o.has_floor && r.floor != o.floor)) continue;
      r.flags |= kFlagOutvoted;
      std::size_t here = 0, site_wide = 0;
      double farthest_m = 0.0;
      for (const OutvotedContributor& c : o.outvoted) {
        if (c.site_wide) {
          ++site_wide;
        } else {
          ++here;
          farthest_m = std::max(farthest_m, c.distance_m);
        }
      }
      const auto contributors = [](std::size_t n) {
        return std::to_string(n) + (n == 1 ? " contributor" : " contributors");
      };
      std::string note;
      if (here > 0) {
        note = "readings of " + contributors(here) + " left out: up to " +
               std::to_string(static_cast<long long>(std::lround(farthest_m))) +
               " m from the other " + std::to_string(o.voters - here) + " contributors' estimate";
      }
      if (site_wide > 0) {
        if (!note.empty()) note += "; ";
        note += "readings of " + contributors(site_wide) +
                " left out: disagreed with the others on most APs";
      }
      r.note = r.note.empty() ? note : r.note + "; " + note;
    }
  }
}

}  // namespace apmap::locate
