#include "apmap/locate/dual_band.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace apmap::locate {
namespace {

using Mac48 = std::uint64_t;  // the six octets, first octet most significant

constexpr Mac48 kLocalBit = Mac48{0x02} << 40;  // universal/local bit of the first octet (F1)
constexpr Mac48 kGroupBit = Mac48{0x01} << 40;  // individual/group bit of the first octet (F1)
constexpr Mac48 kLastOctet = 0xff;

// Band edges, MHz: 2.4 GHz ends below 3000 MHz (2400–2495), 5 GHz runs 4900 (4.9 GHz channels)
// up to 5925, where the 6 GHz band (5925–7125) starts.
constexpr double k2g4MaxMhz = 3000.0;
constexpr double k5gMinMhz = 4900.0;
constexpr double k6gMinMhz = 5925.0;
constexpr double k6gMaxMhz = 7125.0;
// One channel: less than half the 5 MHz raster of 802.11 channel centres apart.
constexpr double kSameChannelMhz = 2.5;

enum class Band { kUnknown, k2g4, k5g, k6g, kOther };

Band BandOf(double freq_mhz) {
  if (!std::isfinite(freq_mhz) || freq_mhz <= 0.0) return Band::kUnknown;
  if (freq_mhz < k2g4MaxMhz) return Band::k2g4;
  if (freq_mhz >= k5gMinMhz && freq_mhz < k6gMinMhz) return Band::k5g;
  if (freq_mhz >= k6gMinMhz && freq_mhz <= k6gMaxMhz) return Band::k6g;
  return Band::kOther;
}

enum class MacRelation { kNone, kNear, kDerived };

MacRelation RelateMacs(Mac48 a, Mac48 b, int block_bits) {
  const Mac48 diff = a ^ b;
  if (diff == kLocalBit) return MacRelation::kDerived;
  const Mac48 block_mask = (Mac48{1} << block_bits) - 1;
  return diff != 0 && (diff & ~block_mask) == 0 ? MacRelation::kNear : MacRelation::kNone;
}

enum class FrequencyRelation { kUnknown, kSameChannel, kCrossBand, kSameBandOtherChannel };

struct Candidate {
  Mac48 mac = 0;
  std::size_t index = 0;  // into the input
  Band band = Band::kUnknown;
};

FrequencyRelation RelateFrequencies(const Candidate& a, const Candidate& b,
                                    std::span<const BssidSummary> bssids) {
  if (a.band == Band::kUnknown || b.band == Band::kUnknown) return FrequencyRelation::kUnknown;
  if (a.band != b.band) return FrequencyRelation::kCrossBand;
  const double delta_mhz = std::abs(bssids[a.index].freq_mhz - bssids[b.index].freq_mhz);
  return delta_mhz < kSameChannelMhz ? FrequencyRelation::kSameChannel
                                     : FrequencyRelation::kSameBandOtherChannel;
}

double DistanceM(const BssidSummary& a, const BssidSummary& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

bool FloorsConflict(const BssidSummary& a, const BssidSummary& b) {
  return a.has_floor && b.has_floor && a.floor != b.floor;
}

// The pair rule of the header; true when a and b may be one physical AP. CanJoin repeats the
// floor, place and channel checks for whole groups; here they keep the pair list short.
bool IsPair(const Candidate& a, const Candidate& b, std::span<const BssidSummary> bssids,
            const DualBandSettings& settings) {
  const BssidSummary& sa = bssids[a.index];
  const BssidSummary& sb = bssids[b.index];
  const MacRelation mac = RelateMacs(a.mac, b.mac, settings.block_bits);
  if (mac == MacRelation::kNone) return false;
  if (FloorsConflict(sa, sb) || DistanceM(sa, sb) > settings.max_distance_m) return false;
  switch (RelateFrequencies(a, b, bssids)) {
    case FrequencyRelation::kSameChannel:
      return true;
    case FrequencyRelation::kCrossBand:
      return mac == MacRelation::kDerived || sa.ssid == sb.ssid;
    case FrequencyRelation::kSameBandOtherChannel:
      return false;
    case FrequencyRelation::kUnknown:
      return mac == MacRelation::kDerived;
  }
  return false;
}

// May the members of two groups form one group (the grouping rule of the header)?
bool CanJoin(const std::vector<std::size_t>& group_a, const std::vector<std::size_t>& group_b,
             std::span<const Candidate> candidates, std::span<const BssidSummary> bssids,
             double max_distance_m) {
  for (const std::size_t i : group_a) {
    for (const std::size_t j : group_b) {
      const Candidate& a = candidates[i];
      const Candidate& b = candidates[j];
      const BssidSummary& sa = bssids[a.index];
      const BssidSummary& sb = bssids[b.index];
      if (FloorsConflict(sa, sb) || DistanceM(sa, sb) > max_distance_m) return false;
      if (RelateFrequencies(a, b, bssids) == FrequencyRelation::kSameBandOtherChannel) {
        return false;
      }
    }
  }
  return true;
}

struct Pair {
  double distance_m = 0.0;
  std::size_t a = 0, b = 0;  // a < b, into the candidates (which are in MAC order)
};

std::size_t FindRoot(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

void DualBandSettings::Validate() const {
  if (block_bits < 0 || block_bits > 8) {
    throw std::invalid_argument("dual band: block_bits must be in 0 … 8");
  }
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    throw std::invalid_argument("dual band: max_distance_m must be finite and > 0");
  }
}

std::optional<std::array<std::uint8_t, 6>> ParseMac(std::string_view text) {
  constexpr std::size_t kLength = 17;  // "xx:xx:xx:xx:xx:xx"
  if (text.size() != kLength) return std::nullopt;
  const char separator = text[2];
  if (separator != ':' && separator != '-') return std::nullopt;
  const auto hex = [](char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::array<std::uint8_t, 6> octets{};
  for (std::size_t k = 0; k < octets.size(); ++k) {
    const std::size_t at = 3 * k;
    if (k > 0 && text[at - 1] != separator) return std::nullopt;
    const int hi = hex(text[at]), lo = hex(text[at + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    octets[k] = static_cast<std::uint8_t>(16 * hi + lo);
  }
  return octets;
}

std::vector<std::vector<std::size_t>> GroupDualBand(std::span<const BssidSummary> bssids,
                                                    const DualBandSettings& settings) {
  settings.Validate();
  if (!settings.enabled) return {};

  // Candidates in MAC order; repeated MACs are left alone (which copy would be the AP?).
  std::vector<Candidate> all;
  for (std::size_t i = 0; i < bssids.size(); ++i) {
    const BssidSummary& s = bssids[i];
    const auto octets = ParseMac(s.bssid);
    if (!octets || s.n_meas == 0 || !std::isfinite(s.x_m) || !std::isfinite(s.y_m)) continue;
    Mac48 mac = 0;
    for (const std::uint8_t octet : *octets) mac = (mac << 8) | octet;
    if ((mac & kGroupBit) != 0) continue;
    all.push_back({mac, i, BandOf(s.freq_mhz)});
  }
  std::sort(all.begin(), all.end(),
            [](const Candidate& a, const Candidate& b) { return a.mac < b.mac; });
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t end = i + 1;
    while (end < all.size() && all[end].mac == all[i].mac) ++end;
    if (end == i + 1) candidates.push_back(all[i]);
    i = end;
  }

  // Related MACs agree outside the local bit and the last octet (block_bits ≤ 8): compare
  // within such buckets.
  const auto bucket = [](Mac48 mac) { return mac & ~(kLocalBit | kLastOctet); };
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(bucket(candidates[a].mac), a) < std::pair(bucket(candidates[b].mac), b);
  });
  std::vector<Pair> pairs;
  for (std::size_t first = 0; first < order.size();) {
    std::size_t end = first + 1;
    const Mac48 key = bucket(candidates[order[first]].mac);
    while (end < order.size() && bucket(candidates[order[end]].mac) == key) ++end;
    for (std::size_t p = first; p < end; ++p) {
      for (std::size_t q = p + 1; q < end; ++q) {
        const std::size_t a = std::min(order[p], order[q]), b = std::max(order[p], order[q]);
        if (IsPair(candidates[a], candidates[b], bssids, settings)) {
          pairs.push_back(
              {DistanceM(bssids[candidates[a].index], bssids[candidates[b].index]), a, b});
        }
      }
    }
    first = end;
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& p, const Pair& q) {
    return std::tie(p.distance_m, p.a, p.b) < std::tie(q.distance_m, q.a, q.b);
  });

  // Union-find; members[root] lists the group (indices into candidates).
  std::vector<std::size_t> parent(candidates.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::vector<std::vector<std::size_t>> members(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) members[i] = {i};
  for (const Pair& pair : pairs) {
    std::size_t ra = FindRoot(parent, pair.a), rb = FindRoot(parent, pair.b);
    if (ra == rb) continue;
    if (!CanJoin(members[ra], members[rb], candidates, bssids, settings.max_distance_m)) continue;
    if (ra > rb) std::swap(ra, rb);  // the root stays the smallest MAC
    parent[rb] = ra;
    members[ra].insert(members[ra].end(), members[rb].begin(), members[rb].end());
    members[rb].clear();
  }

  // Roots are visited in MAC order and are their group's smallest MAC.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t root = 0; root < candidates.size(); ++root) {
    std::vector<std::size_t>& group = members[root];
    if (parent[root] != root || group.size() < 2) continue;
    std::sort(group.begin(), group.end());
    std::vector<std::size_t> indices;
    indices.reserve(group.size());
    for (const std::size_t c : group) indices.push_back(candidates[c].index);
    groups.push_back(std::move(indices));
  }
  return groups;
}

}  // namespace apmap::locate
