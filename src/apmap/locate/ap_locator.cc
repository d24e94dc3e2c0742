#include "apmap/locate/ap_locator.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "apmap/locate/baselines.h"

namespace apmap::locate {
namespace {

constexpr std::pair<Method, std::string_view> kMethodNames[] = {
    {Method::kThesis, "thesis"},     {Method::kLogLikelihood, "loglik"}, {Method::kJoint, "joint"},
    {Method::kCentroid, "centroid"}, {Method::kStrongest, "strongest"},  {Method::kBbox, "bbox"}};

void SetPoint(ApResult& r, const PointEstimate& p, std::string_view method) {
  r.has_position = p.ok;
  if (!p.ok) return;
  r.x_m = p.x_m;
  r.y_m = p.y_m;
  r.method = method;
}

void Fallback(ApResult& r, std::span<const Measurement> m, std::string note) {
  SetPoint(r, StrongestSample(m), "strongest");
  r.flags |= kFlagFallback;
  r.note = std::move(note);
  r.a_m2 = r.area95_m2 = r.r95_m = kNoValue;
}

}  // namespace

std::string_view MethodName(Method method) {
  for (const auto& [m, name] : kMethodNames) {
    if (m == method) return name;
  }
  return "unknown";
}

std::optional<Method> MethodFromName(std::string_view name) {
  for (const auto& [m, n] : kMethodNames) {
    if (n == name) return m;
  }
  return std::nullopt;
}

void LocateSettings::Validate() const {
  grid.Validate();
  joint.Validate();
  if (min_measurements < 1 || threads < 0) {
    throw std::invalid_argument("min_measurements >= 1 and threads >= 0 required");
  }
}

ApResult LocateOne(std::span<const Measurement> measurements, const LocateSettings& settings) {
  ApResult r;
  r.n_meas = measurements.size();
  if (measurements.empty()) {
    r.flags |= kFlagNoEstimate;
    return r;
  }
  if (settings.keep_grids) r.used.assign(measurements.begin(), measurements.end());
  const bool grid_method = settings.method == Method::kThesis ||
                           settings.method == Method::kLogLikelihood ||
                           settings.method == Method::kJoint;
  if (grid_method && static_cast<int>(measurements.size()) < settings.min_measurements) {
    Fallback(r, measurements, "too few measurements");
    return r;
  }
  switch (settings.method) {
    case Method::kStrongest:
      SetPoint(r, StrongestSample(measurements), "strongest");
      break;
    case Method::kCentroid:
      SetPoint(r, WeightedCentroid(measurements), "centroid");
      break;
    case Method::kBbox:
      SetPoint(r, BoundingBoxCentre(measurements), "bbox");
      break;
    case Method::kThesis:
    case Method::kLogLikelihood: {
      GridEstimatorSettings g = settings.grid;
      g.rings.fusion = settings.method == Method::kThesis ? Fusion::kSum : Fusion::kLogLikelihood;
      g.keep_grid = settings.keep_grids;
      GridEstimate est = EstimateOnGrid(measurements, g);
      if (!est.ok) {
        Fallback(r, measurements, est.failure);
        break;
      }
      r.has_position = true;
      r.x_m = est.x_m;
      r.y_m = est.y_m;
      r.method = MethodName(settings.method);
      r.a_m2 = est.a_m2;
      r.area95_m2 = est.area95_m2;
      r.r95_m = est.r95_m;
      if (settings.keep_grids) r.grid = std::move(est.grid);
      break;
    }
    case Method::kJoint: {
      JointEstimate est = EstimateJoint(measurements, settings.joint, settings.keep_grids);
      if (settings.keep_grids) r.grid = std::move(est.grid);
      if (!est.ok || (est.ill_conditioned && est.grid_at_bound)) {
        // Nothing trustworthy: the profile grid itself ended on a bound of n or C.
        Fallback(r, measurements, est.reason);
        break;
      }
      if (est.ill_conditioned) {  // the grid estimate stands; the refinement is not used
        est.x_m = est.grid_x_m;
        est.y_m = est.grid_y_m;
        r.flags |= kFlagFallback;
        r.note = est.reason + " (grid estimate kept)";
      }
      r.has_position = true;
      r.x_m = est.x_m;
      r.y_m = est.y_m;
      r.method = "joint";
      r.a_m2 = est.a_m2;
      r.area95_m2 = est.area95_m2;
      r.r95_m = est.r95_m;
      r.c_dbm = est.c_dbm;
      r.n = est.n;
      break;
    }
  }
  if (!r.has_position) r.flags |= kFlagNoEstimate;
  return r;
}

LocateSummary LocateAccessPoints(std::span<const Measurement> measurements,
                                 const LocateSettings& settings,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  settings.Validate();
  LocateSummary summary;
  summary.measurements_in = measurements.size();
  struct Group {
    std::string ssid;
    std::vector<Measurement> usable;
    bool bad_rssi = false;
  };
  std::map<std::string, Group> groups;
  for (const Measurement& m : measurements) {
    Group& g = groups[m.bssid];
    if (g.ssid.empty()) g.ssid = m.ssid;
    if (!IsUsableMeasurement(m)) {
      ++summary.measurements_unusable;
      g.bad_rssi = true;
      continue;
    }
    g.usable.push_back(m);
  }
  struct Job {
    const std::string* bssid;
    Group* group;
  };
  std::vector<Job> jobs;
  for (auto& [bssid, g] : groups) {
    if (settings.hygiene.skip_nomap && IsNomapSsid(g.ssid)) {
      ++summary.aps_nomap;
      continue;
    }
    jobs.push_back({&bssid, &g});
  }
  summary.aps.resize(jobs.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex progress_mutex;
  const auto worker = [&]() {
    for (std::size_t k = next++; k < jobs.size(); k = next++) {
      Group& g = *jobs[k].group;
      // Floor where heard strongest (ties: more measurements); only that floor is used.
      std::map<int, std::pair<double, std::size_t>> floors;  // floor → (max RSSI, count)
      for (const Measurement& m : g.usable) {
        auto [it, inserted] = floors.try_emplace(m.has_floor ? m.floor : 0, m.rssi_dbm, 0);
        it->second.first = std::max(it->second.first, m.rssi_dbm);
        ++it->second.second;
      }
      std::vector<Measurement> own;
      int floor = 0;
      bool has_floor = false;
      if (floors.size() > 1) {
        auto best = floors.begin();
        for (auto it = floors.begin(); it != floors.end(); ++it) {
          if (it->second > best->second) best = it;
        }
        floor = best->first;
        for (const Measurement& m : g.usable) {
          if ((m.has_floor ? m.floor : 0) == floor) own.push_back(m);
        }
      } else {
        own = g.usable;
      }
      for (const Measurement& m : own) {
        if (m.has_floor) {
          has_floor = true;
          floor = m.floor;
          break;
        }
      }
      ApResult r = LocateOne(own, settings);
      r.bssid = *jobs[k].bssid;
      r.ssid = g.ssid;
      r.floor = floor;
      r.has_floor = has_floor;
      r.flags |= HygieneFlags(own, r.bssid, settings.hygiene);
      if (g.bad_rssi) r.flags |= kFlagBadRssi;
      if (floors.size() > 1) r.flags |= kFlagMultiFloor;
      summary.aps[k] = std::move(r);
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(++done, jobs.size());
      }
    }
  };
  unsigned threads = settings.threads > 0 ? static_cast<unsigned>(settings.threads)
                                          : std::max(1u, std::thread::hardware_concurrency());
  threads =
      std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(jobs.size(), 1)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return summary;
}

}  // namespace apmap::locate
