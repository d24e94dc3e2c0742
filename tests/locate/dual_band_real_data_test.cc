// Dual-band grouping (dual_band.h) on real WiFi scans: the 18 walks of msilc-site2-f4 (a mall,
// 1688 BSSIDs placed at their sighting time on the waypoint track, as the pedestrian tracker
// places them). Truth for the H3C APs (OUI 04:40:a9) is their address block (dual_band.h, F6),
// itself checked here against the bands; other vendors have no truth and only count. The bounds
// are what the rule achieves, plus a small margin, so that a regression fails; skipped where
// ../shared/data is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "apmap/formats/logs/ms_ilc.h"
#include "apmap/locate/dual_band.h"
#include "test_data.h"

namespace apmap::locate {
namespace {

constexpr double kMaxAgeS = 30.0;  // as TrackerSettings::max_observation_age_s

struct Sightings {
  std::vector<double> freqs_mhz;
  std::map<std::string, int> ssid_counts;
  double max_rssi_dbm = -1e9, x_m = 0.0, y_m = 0.0;
  std::size_t n = 0;
};

// One summary per BSSID: each sighting (t_scan − age, repeats of a sighting skipped) at the
// waypoint track interpolated to that time; median frequency, most frequent SSID.
std::vector<BssidSummary> MsIlcSummaries(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::map<std::string, Sightings> by_bssid;
  for (const auto& file : files) {
    const formats::SensorLog log = formats::ReadMsIlc(file);
    const auto& truth = log.truth;
    std::map<std::string, double> last_sighting_s;
    for (const WifiScan& scan : log.wifi) {
      for (const WifiObservation& obs : scan.observations) {
        if (obs.age_s > kMaxAgeS) continue;
        // Whole ms, as in the log: t_scan − age of two scans repeating one sighting can differ
        // in the last bit and must still count as one sighting.
        const double t_s = std::round((scan.t_s - obs.age_s) * 1000.0) / 1000.0;
        const auto [it, inserted] = last_sighting_s.try_emplace(obs.bssid, t_s);
        if (!inserted) {
          if (t_s <= it->second) continue;
          it->second = t_s;
        }
        const auto after =
            std::lower_bound(truth.begin(), truth.end(), t_s,
                             [](const TruthPoint& p, double t) { return p.t_s < t; });
        if (after == truth.begin() || after == truth.end()) continue;  // outside the track
        const TruthPoint& p0 = *(after - 1);
        const TruthPoint& p1 = *after;
        const double a = (t_s - p0.t_s) / (p1.t_s - p0.t_s);
        Sightings& s = by_bssid[obs.bssid];
        s.freqs_mhz.push_back(obs.freq_mhz);
        ++s.ssid_counts[obs.ssid];
        ++s.n;
        if (obs.rssi_dbm > s.max_rssi_dbm) {
          s.max_rssi_dbm = obs.rssi_dbm;
          s.x_m = p0.x_m + a * (p1.x_m - p0.x_m);
          s.y_m = p0.y_m + a * (p1.y_m - p0.y_m);
        }
      }
    }
  }
  std::vector<BssidSummary> out;
  for (auto& [bssid, s] : by_bssid) {
    std::sort(s.freqs_mhz.begin(), s.freqs_mhz.end());
    const std::size_t m = s.freqs_mhz.size() / 2;
    BssidSummary summary;
    summary.bssid = bssid;
    summary.freq_mhz =
        s.freqs_mhz.size() % 2 == 1 ? s.freqs_mhz[m] : 0.5 * (s.freqs_mhz[m - 1] + s.freqs_mhz[m]);
    summary.ssid =
        std::max_element(s.ssid_counts.begin(), s.ssid_counts.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; })
            ->first;
    summary.x_m = s.x_m;
    summary.y_m = s.y_m;
    summary.max_rssi_dbm = s.max_rssi_dbm;
    summary.n_meas = s.n;
    out.push_back(std::move(summary));
  }
  return out;
}

std::uint64_t MacValue(const std::string& bssid) {
  const std::optional<std::array<std::uint8_t, 6>> octets = ParseMac(bssid);
  std::uint64_t v = 0;
  for (const std::uint8_t octet : octets.value()) v = (v << 8) | octet;
  return v;
}

// The AP an H3C BSSID belongs to (F6): 32-address blocks in 04:40:a9:{a1,fa,fb}, 48-address
// blocks from …:50:00 in 04:40:a9:52; nullopt for everything else.
std::optional<std::pair<std::string, std::uint64_t>> H3cAp(const std::string& bssid) {
  const std::string prefix = bssid.substr(0, 11);
  const std::uint64_t low = MacValue(bssid) & 0xffff;
  if (prefix == "04:40:a9:a1" || prefix == "04:40:a9:fa" || prefix == "04:40:a9:fb") {
    return std::pair(prefix, low >> 5);
  }
  if (prefix == "04:40:a9:52" && low >= 0x5000) return std::pair(prefix, (low - 0x5000) / 48);
  return std::nullopt;
}

TEST(DualBandRealData, MsIlcH3cAccessPoints) {
  APMAP_REQUIRE_SHARED_DATA("msilc-site2-f4/path_data_files");
  const std::vector<BssidSummary> v =
      MsIlcSummaries(apmap::testing::SharedDataPath("msilc-site2-f4/path_data_files"));
  ASSERT_EQ(v.size(), 1688u);

  // The truth model itself: in the 32-block families 5 GHz sits at an even, 2.4 GHz at an odd
  // high nibble of the last octet, without exception.
  std::size_t in_32_blocks = 0, parity_breaks = 0;
  for (const BssidSummary& s : v) {
    const auto ap = H3cAp(s.bssid);
    if (!ap || ap->first == "04:40:a9:52") continue;
    ++in_32_blocks;
    const bool odd_nibble = ((MacValue(s.bssid) >> 4) & 1) == 1;
    if (odd_nibble != (s.freq_mhz < 3000.0)) ++parity_breaks;
  }
  EXPECT_EQ(in_32_blocks, 1010u);
  EXPECT_EQ(parity_breaks, 0u);

  const auto groups = GroupDualBand(v, DualBandSettings{});
  std::size_t merged_aps = 0;  // groups joining BSSIDs of two H3C APs
  std::map<std::size_t, std::size_t> group_of;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::set<std::pair<std::string, std::uint64_t>> aps;
    for (const std::size_t i : groups[g]) {
      group_of[i] = g;
      if (const auto ap = H3cAp(v[i].bssid)) aps.insert(*ap);
    }
    if (aps.size() > 1) ++merged_aps;
  }
  EXPECT_EQ(merged_aps, 0u);

  // Share of same-AP BSSID pairs that ended in one group (the rest: strongest samples more
  // than 20 m apart, different channel medians, two 5 GHz radios of a tri-radio AP).
  std::map<std::pair<std::string, std::uint64_t>, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (const auto ap = H3cAp(v[i].bssid)) members[*ap].push_back(i);
  }
  std::size_t pairs = 0, joined = 0;
  for (const auto& [ap, indices] : members) {
    for (std::size_t p = 0; p < indices.size(); ++p) {
      for (std::size_t q = p + 1; q < indices.size(); ++q) {
        ++pairs;
        const auto gp = group_of.find(indices[p]), gq = group_of.find(indices[q]);
        if (gp != group_of.end() && gq != group_of.end() && gp->second == gq->second) ++joined;
      }
    }
  }
  const double joined_share = static_cast<double>(joined) / static_cast<double>(pairs);
  EXPECT_GT(joined_share, 0.75);  // achieved 0.762 (1546 of 2029 pairs)
  EXPECT_EQ(groups.size(), 386u);

  // Without frequencies only universal/local twins remain: Ubiquiti fc:/fe:ec:da:a8:9e:4b and
  // 3c:/3e:f5:cc:b1:95:22 (the twin fc:/fe:ec:da:a8:97:28 has its strongest samples 22 m apart).
  std::vector<BssidSummary> no_freq = v;
  for (BssidSummary& s : no_freq) s.freq_mhz = 0.0;
  std::vector<std::vector<std::string>> twins;
  for (const auto& g : GroupDualBand(no_freq, DualBandSettings{})) {
    twins.emplace_back();
    for (const std::size_t i : g) twins.back().push_back(v[i].bssid);
  }
  const std::vector<std::vector<std::string>> expected{{"3c:f5:cc:b1:95:22", "3e:f5:cc:b1:95:22"},
                                                       {"fc:ec:da:a8:9e:4b", "fe:ec:da:a8:9e:4b"}};
  EXPECT_EQ(twins, expected);
}

}  // namespace
}  // namespace apmap::locate
