#include "apmap/locate/locate_jobs.h"

#include <algorithm>
#include <map>
#include <utility>

namespace apmap::locate {

Job MakeJob(std::string bssid, std::string ssid, std::vector<Measurement> usable, bool bad_rssi) {
  Job job{std::move(bssid), std::move(ssid), {}, 0, false, false, bad_rssi, 0.0, {}};
  // Floor where heard strongest (ties: more measurements); only that floor is used.
  std::map<int, std::pair<double, std::size_t>> floors;  // floor → (max RSSI, count)
  for (const Measurement& m : usable) {
    auto [it, inserted] = floors.try_emplace(m.has_floor ? m.floor : 0, m.rssi_dbm, 0);
    it->second.first = std::max(it->second.first, m.rssi_dbm);
    ++it->second.second;
  }
  if (floors.size() > 1) {
    auto best = floors.begin();
    for (auto it = floors.begin(); it != floors.end(); ++it) {
      if (it->second > best->second) best = it;
    }
    for (Measurement& m : usable) {
      if ((m.has_floor ? m.floor : 0) == best->first) job.own.push_back(std::move(m));
    }
    job.multi_floor = true;
  } else {
    job.own = std::move(usable);
  }
  for (const Measurement& m : job.own) {
    if (m.has_floor) {
      job.has_floor = true;
      job.floor = m.floor;
      break;
    }
  }
  std::vector<double> freqs;
  for (const Measurement& m : job.own) {
    if (m.freq_mhz > 0.0) freqs.push_back(m.freq_mhz);
  }
  if (!freqs.empty()) {
    // The upper middle element, not core's interpolated Quantile: the job's frequency must be
    // one of the channel frequencies heard (the mean of 2412 and 5180 MHz is no channel).
    std::nth_element(freqs.begin(), freqs.begin() + static_cast<std::ptrdiff_t>(freqs.size() / 2),
                     freqs.end());
    job.freq_mhz = freqs[freqs.size() / 2];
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
    const Measurement& strongest = *std::max_element(
        job.own.begin(), job.own.end(),
        [](const Measurement& a, const Measurement& c) { return a.rssi_dbm < c.rssi_dbm; });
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
