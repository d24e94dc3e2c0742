#include "apmap/locate/ap_locator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "apmap/core/parallel_for.h"
#include "apmap/locate/baselines.h"
#include "apmap/locate/dual_band.h"
#include "apmap/locate/field_method.h"
#include "apmap/locate/scan_coverage.h"

namespace apmap::locate {
namespace {

constexpr std::pair<Method, std::string_view> kMethodNames[] = {
    {Method::kField, "field"},          {Method::kThesis, "thesis"},
    {Method::kLogLikelihood, "loglik"}, {Method::kJoint, "joint"},
    {Method::kCentroid, "centroid"},    {Method::kTopCentroid, "centroid10"},
    {Method::kStrongest, "strongest"},  {Method::kBbox, "bbox"}};
constexpr Method kAllMethods[] = {Method::kField,     Method::kThesis,   Method::kLogLikelihood,
                                  Method::kJoint,     Method::kCentroid, Method::kTopCentroid,
                                  Method::kStrongest, Method::kBbox};

bool UsesJoint(Method m) { return m == Method::kJoint || m == Method::kField; }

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

// The joint estimate into r (shared by single BSSIDs and merged groups).
void SetJoint(ApResult& r, JointEstimate est, std::span<const Measurement> m, bool keep_grid) {
  if (keep_grid) r.grid = std::move(est.grid);
  if (!est.ok || (est.ill_conditioned && est.grid_at_bound)) {
    // Nothing trustworthy: the profile grid itself ended on a bound of n or C.
    Fallback(r, m, est.reason);
    return;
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
}

}  // namespace

std::string_view MethodName(Method method) {
  for (const auto& [m, name] : kMethodNames) {
    if (m == method) return name;
  }
  return "unknown";
}

std::span<const Method> AllMethods() { return kAllMethods; }

std::optional<Method> MethodFromName(std::string_view name) {
  for (const auto& [m, n] : kMethodNames) {
    if (n == name) return m;
  }
  return std::nullopt;
}

void LocateSettings::Validate() const {
  grid.Validate();
  joint.Validate();
  field.Validate();
  merge_bssids.Validate();
  if (min_measurements < 1 || threads < 0) {
    throw std::invalid_argument("min_measurements >= 1 and threads >= 0 required");
  }
  if (site_prior_min_aps < 1 || !(site_c_prior_std_db > 0.0)) {
    throw std::invalid_argument("site_prior_min_aps >= 1 and site_c_prior_std_db > 0 required");
  }
}

ApResult LocateOne(std::span<const Measurement> measurements, const LocateSettings& settings,
                   std::span<const MissPoint> misses) {
  ApResult r;
  r.n_meas = measurements.size();
  if (measurements.empty()) {
    r.flags |= kFlagNoEstimate;
    return r;
  }
  if (settings.keep_grids) r.used.assign(measurements.begin(), measurements.end());
  // (field falls back on its own: field_method.h)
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
    case Method::kTopCentroid:
      SetPoint(r, TopWeightedCentroid(measurements, 10), "centroid10");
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
      const JointGroup group{measurements, misses, settings.joint.c_prior_dbm};
      SetJoint(r,
               EstimateJoint(std::span<const JointGroup>(&group, 1), settings.joint,
                             settings.keep_grids),
               measurements, settings.keep_grids);
      break;
    }
    case Method::kField: {
      const FieldMethodResult f =
          LocateFieldMethod(measurements, settings.field, settings.joint, misses);
      r.has_position = f.ok;
      if (!f.ok) break;
      r.x_m = f.x_m;
      r.y_m = f.y_m;
      r.method = f.fallback ? "centroid10" : "field";
      r.r95_m = f.r95_m;
      r.area95_m2 = f.area95_m2;
      r.c_dbm = f.c_dbm;
      r.n = f.n;
      r.note = f.note;
      if (f.fallback) r.flags |= kFlagFallback;
      break;
    }
  }
  if (!r.has_position) r.flags |= kFlagNoEstimate;
  return r;
}

namespace {

// One AP to locate: its measurements on the floor where it was heard strongest.
struct Job {
  std::string bssid, ssid;
  std::vector<Measurement> own;
  int floor = 0;
  bool has_floor = false;
  bool multi_floor = false;
  bool bad_rssi = false;
  double freq_mhz = 0.0;          // median frequency of its measurements (0: unknown)
  std::vector<MissPoint> misses;  // scanned places where it was never heard (negative info)
};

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
    std::nth_element(freqs.begin(), freqs.begin() + static_cast<std::ptrdiff_t>(freqs.size() / 2),
                     freqs.end());
    job.freq_mhz = freqs[freqs.size() / 2];
  }
  return job;
}

// Likelihood-ratio test of "one position" against "one position per BSSID": the shared fit
// has 2(G − 1) fewer unknowns; with s² the separate fits' residual variance,
// (SSR_shared − Σ SSR_alone)/s² is χ² with 2(G − 1) degrees of freedom when the BSSIDs are
// one AP. Rejected above the 99.9 % quantile (Wilson–Hilferty): a false merge costs more
// than a missed one, and spatially correlated residuals make the test reject too often, not
// too rarely. A BSSID with too few bins (< min_points) for a fit of its own counts as fitting
// its bins exactly (SSR 0, no degrees of freedom), which only makes the test stricter; s² then
// comes from the others, or from the shared fit when none has a fit of its own.
bool SharedPositionFits(const JointEstimate& shared, std::span<const JointEstimate> alone,
                        int min_points) {
  double ssr = 0.0, dof = 0.0;
  for (const JointEstimate& a : alone) {
    if (a.ok) {
      ssr += a.ssr_db2;
      dof += std::max(a.points - a.unknowns, 1);
    } else if (a.points >= min_points) {
      return false;  // it failed for another reason (grid too large)
    }
  }
  const double s2 =
      dof > 0.0 ? std::max(ssr / dof, 0.25)
                : std::max(shared.ssr_db2 / std::max(shared.points - shared.unknowns, 1), 0.25);
  const double df = 2.0 * static_cast<double>(alone.size() - 1);
  constexpr double kZ999 = 3.090232306167813;
  const double w = 2.0 / (9.0 * df);
  const double quantile = df * std::pow(1.0 - w + kZ999 * std::sqrt(w), 3.0);
  return (shared.ssr_db2 - ssr) / s2 <= quantile;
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

}  // namespace

int RadioBand(double freq_mhz) {
  if (!(freq_mhz > 0.0)) return 0;
  if (freq_mhz < 3000.0) return 2;
  if (freq_mhz < 5925.0) return 5;
  return 6;
}

std::map<int, double> SitePathLossPriors(std::span<const ApResult> results,
                                         std::span<const double> freq_mhz,
                                         const LocateSettings& settings) {
  std::map<int, std::vector<double>> c_by_band;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const ApResult& r = results[k];
    if (r.method != "joint" || (r.flags & kFlagFallback) != 0 || !std::isfinite(r.c_dbm)) continue;
    c_by_band[RadioBand(freq_mhz[k])].push_back(r.c_dbm);
  }
  std::map<int, double> priors;
  for (auto& [band, cs] : c_by_band) {
    if (static_cast<int>(cs.size()) < settings.site_prior_min_aps) continue;
    std::sort(cs.begin(), cs.end());
    const std::size_t h = cs.size() / 2;
    priors[band] = cs.size() % 2 == 1 ? cs[h] : 0.5 * (cs[h - 1] + cs[h]);
  }
  return priors;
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
  std::vector<Job> jobs;
  for (auto& [bssid, g] : groups) {
    if (settings.hygiene.skip_nomap && IsNomapSsid(g.ssid)) {
      ++summary.aps_nomap;
      continue;
    }
    jobs.push_back(MakeJob(bssid, g.ssid, std::move(g.usable), g.bad_rssi));
  }
  groups.clear();
  LocateSettings base = settings;
  if (UsesJoint(settings.method) && settings.joint.negative_information) {
    ScanCoverage coverage(settings.miss_cell_m);
    std::vector<Measurement> all;
    for (const Job& job : jobs) {
      coverage.Add(job.own);
      all.insert(all.end(), job.own.begin(), job.own.end());
    }
    if (!std::isfinite(base.joint.miss_floor_dbm))
      base.joint.miss_floor_dbm = ReceiverFloorDbm(all);
    for (Job& job : jobs) {
      job.misses = coverage.MissesOf(job.own, settings.joint.margin_m, settings.max_misses);
    }
  }

  const unsigned threads = settings.threads > 0 ? static_cast<unsigned>(settings.threads)
                                                : std::max(1u, std::thread::hardware_concurrency());
  // The site prior needs a first pass of every AP without it: progress counts both passes.
  const bool site_pass = UsesJoint(settings.method) && settings.site_prior;
  const std::size_t total = jobs.size() * (site_pass ? 2 : 1);
  std::size_t usable_total = 0;
  for (const Job& job : jobs) usable_total += job.own.size();
  std::size_t done = 0;
  std::mutex progress_mutex;
  // Units of work: one BSSID, or (joint, merge_bssids) the BSSIDs of one physical AP.
  std::vector<std::vector<std::size_t>> units;
  {
    std::vector<std::vector<std::size_t>> merged;
    if (settings.method == Method::kJoint && settings.merge_bssids.enabled) {
      std::vector<BssidSummary> summaries;
      for (const Job& job : jobs) summaries.push_back(SummaryOf(job));
      merged = GroupDualBand(summaries, settings.merge_bssids);
    }
    std::vector<char> in_group(jobs.size(), 0);
    for (const auto& g : merged) {
      for (std::size_t k : g) in_group[k] = 1;
    }
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      if (!in_group[k]) units.push_back({k});
    }
    for (auto& g : merged) units.push_back(std::move(g));
    // Largest first, so that one big AP does not start last and leave the other threads idle
    // (results do not depend on the order: each unit writes its own rows).
    const auto size_of = [&](const std::vector<std::size_t>& unit) {
      std::size_t n = 0;
      for (std::size_t k : unit) n += jobs[k].own.size();
      return n;
    };
    std::stable_sort(units.begin(), units.end(),
                     [&](const auto& a, const auto& b) { return size_of(a) > size_of(b); });
  }
  const auto finish = [&](ApResult& r, const Job& job) {
    r.bssid = job.bssid;
    r.ssid = job.ssid;
    r.floor = job.floor;
    r.has_floor = job.has_floor;
    r.flags |= HygieneFlags(job.own, r.bssid, settings.hygiene);
    if (job.bad_rssi) r.flags |= kFlagBadRssi;
    if (job.multi_floor) r.flags |= kFlagMultiFloor;
  };
  const auto run = [&](const std::function<LocateSettings(std::size_t)>& settings_of,
                       bool use_groups) {
    std::vector<ApResult> results(jobs.size());
    const auto report = [&](std::size_t count) {
      if (!progress) return;
      std::lock_guard<std::mutex> lock(progress_mutex);
      done += count;
      progress(done, total);
    };
    const auto single = [&](std::size_t k) {
      LocateSettings s = settings_of(k);
      // A large AP (or a job of fewer APs than threads) shares its grid between all threads;
      // EstimateOnGrid itself starts none for small grids, and results do not depend on it.
      const bool large = units.size() < threads || jobs[k].own.size() * threads >= usable_total;
      s.grid.threads = large ? static_cast<int>(threads) : 1;
      ApResult r = LocateOne(jobs[k].own, s, jobs[k].misses);
      finish(r, jobs[k]);
      results[k] = std::move(r);
    };
    ParallelFor(units.size(), static_cast<int>(threads), [&](std::size_t u) {
      const std::vector<std::size_t>& unit = units[u];
      if (unit.size() == 1 || !use_groups) {
        for (std::size_t k : unit) single(k);
        report(unit.size());
        return;
      }
      // Each member carries its own prior on C (its band's site prior, or the settings'
      // own, or none), so the unit's settings hold none.
      LocateSettings s = settings_of(unit.front());
      s.joint.c_prior_dbm = kNoValue;
      std::vector<JointGroup> members;
      for (std::size_t k : unit) {
        const JointSettings& own = settings_of(k).joint;
        members.push_back({jobs[k].own, jobs[k].misses, own.c_prior_dbm, own.c_prior_std_db});
      }
      const JointEstimate est = EstimateJoint(members, s.joint, s.keep_grids);
      // Members the shared fit left out (too few bins of their own) are located alone; the
      // likelihood-ratio test compares the shared fit with the fitted members' own fits.
      std::vector<std::size_t> fitted;
      for (std::size_t g = 0; g < unit.size(); ++g) {
        if (est.ok && std::isfinite(est.group_c_dbm[g])) {
          fitted.push_back(g);
        } else {
          single(unit[g]);
        }
      }
      std::vector<JointEstimate> alone;
      for (std::size_t g : fitted) {
        alone.push_back(EstimateJoint(std::span<const JointGroup>(&members[g], 1), s.joint, false));
      }
      if (fitted.size() < 2 || est.ill_conditioned ||
          !SharedPositionFits(est, alone, s.joint.min_points)) {
        // each BSSID on its own, as if not merged
        for (std::size_t g : fitted) single(unit[g]);
        report(unit.size());
        return;
      }
      for (std::size_t g : fitted) {
        const Job& job = jobs[unit[g]];
        ApResult r;
        r.n_meas = job.own.size();
        if (s.keep_grids) r.used = job.own;
        SetJoint(r, est, job.own, s.keep_grids);
        r.c_dbm = est.group_c_dbm[g];
        r.n = est.group_n[g];
        r.flags |= kFlagMerged;
        std::string others;
        for (std::size_t h : fitted) {
          if (h != g) others += (others.empty() ? "" : " ") + jobs[unit[h]].bssid;
        }
        r.note = "one AP with " + others;
        finish(r, job);
        results[unit[g]] = std::move(r);
      }
      report(unit.size());
    });
    return results;
  };
  if (!site_pass) {
    summary.aps = run([&](std::size_t) { return base; }, true);
    return summary;
  }
  // The first pass only has to deliver the C of well-conditioned fits: a 4× coarser profile
  // grid (the refinement recovers the resolution) and no uncertainty terms.
  LocateSettings first = base;
  first.keep_grids = false;
  first.method = Method::kJoint;  // the field method's joint part takes the same prior
  first.joint.res_m = 4.0 * settings.joint.res_m;
  first.joint.model_error = false;
  first.joint.jackknife_sectors = 0;
  const std::vector<ApResult> pass1 = run([&](std::size_t) { return first; }, false);
  std::vector<double> freqs;
  for (const Job& job : jobs) freqs.push_back(job.freq_mhz);
  summary.site_c_prior_dbm = SitePathLossPriors(pass1, freqs, settings);
  summary.aps = run(
      [&](std::size_t k) {
        LocateSettings s = base;
        const auto it = summary.site_c_prior_dbm.find(RadioBand(jobs[k].freq_mhz));
        if (it != summary.site_c_prior_dbm.end()) {
          s.joint.c_prior_dbm = it->second;
          s.joint.c_prior_std_db = settings.site_c_prior_std_db;
        }
        return s;
      },
      true);
  return summary;
}

}  // namespace apmap::locate
