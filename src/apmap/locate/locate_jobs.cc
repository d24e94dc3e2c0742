#include "apmap/locate/locate_jobs.h"

#include <algorithm>
#include <map>
#include <utility>

namespace apmap::locate {

Job MakeJob(std::string bssid, std::string ssid, ReadingBuffer usable, bool bad_rssi,
            const ReadingTables& tables) {
  Job job{std::move(bssid), std::move(ssid), {}, 0, false, false, bad_rssi, 0.0, {}};
  const auto floor_of = [&](const Reading& r) {
    const FloorBand& fb = tables.floor_band(r.floor_band);
    return fb.has_floor ? fb.floor : 0;
  };
  // Floor where heard strongest (ties: more measurements); only that floor is used.
  std::map<int, std::pair<double, std::size_t>> floors;  // floor → (max RSSI, count)
  for (const Reading& r : usable) {
    auto [it, inserted] = floors.try_emplace(floor_of(r), r.rssi_dbm, 0);
    it->second.first = std::max(it->second.first, r.rssi_dbm);
    ++it->second.second;
  }
  if (floors.empty()) return job;
  auto best = floors.begin();
  for (auto it = floors.begin(); it != floors.end(); ++it) {
    if (it->second > best->second) best = it;
  }
  job.multi_floor = floors.size() > 1;
  if (job.multi_floor) {
    usable.KeepIf([&](const Reading& r) { return floor_of(r) == best->first; });
  }
  job.own = std::move(usable);
  for (const Reading& r : job.own) {
    const FloorBand& fb = tables.floor_band(r.floor_band);
    if (fb.has_floor) {
      job.has_floor = true;
      job.floor = fb.floor;
      break;
    }
  }
  // The frequencies heard, counted by value: the same median as sorting one per reading.
  std::map<double, std::size_t> freq_counts;
  std::size_t freq_total = 0;
  for (const Reading& r : job.own) {
    const double f = tables.floor_band(r.floor_band).freq_mhz;
    if (f > 0.0) {
      ++freq_counts[f];
      ++freq_total;
    }
  }
  // The upper middle element, not core's interpolated Quantile: the job's frequency must be
  // one of the channel frequencies heard (the mean of 2412 and 5180 MHz is no channel).
  std::size_t below = 0;
  for (const auto& [f, count] : freq_counts) {
    below += count;
    if (below > freq_total / 2) {
      job.freq_mhz = f;
      break;
    }
  }
  return job;
}

BssidSummary SummaryOf(const Job& job) {
  BssidSummary b;
  b.bssid = job.bssid;
  b.ssid = job.ssid;
  b.freq_mhz = job.freq_mhz;
  b.n_meas = job.own.size();
  b.floor = job.floor;
  b.has_floor = job.has_floor;
  if (!job.own.empty()) {
    const Reading& strongest = *std::max_element(
        job.own.begin(), job.own.end(),
        [](const Reading& a, const Reading& c) { return a.rssi_dbm < c.rssi_dbm; });
    b.x_m = strongest.x_m;
    b.y_m = strongest.y_m;
    b.max_rssi_dbm = strongest.rssi_dbm;
  }
  return b;
}

std::vector<std::vector<std::size_t>> WorkUnits(const std::vector<Job>& jobs,
                                                std::vector<std::vector<std::size_t>> groups) {
  std::vector<std::vector<std::size_t>> units;
  std::vector<char> in_group(jobs.size(), 0);
  for (const auto& g : groups) {
    for (std::size_t k : g) in_group[k] = 1;
  }
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (!in_group[k]) units.push_back({k});
  }
  for (auto& g : groups) units.push_back(std::move(g));
  const auto size_of = [&](const std::vector<std::size_t>& unit) {
    std::size_t n = 0;
    for (std::size_t k : unit) n += jobs[k].own.size();
    return n;
  };
  std::stable_sort(units.begin(), units.end(),
                   [&](const auto& a, const auto& b) { return size_of(a) > size_of(b); });
  return units;
}

}  // namespace apmap::locate
