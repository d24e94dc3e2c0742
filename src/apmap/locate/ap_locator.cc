#include "apmap/locate/ap_locator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>

#include "apmap/core/parallel_for.h"
#include "apmap/locate/baselines.h"
#include "apmap/locate/bssid_readings.h"
#include "apmap/locate/dual_band.h"
#include "apmap/locate/field_method.h"
#include "apmap/locate/locate_jobs.h"
#include "apmap/locate/scan_coverage.h"
#include "apmap/locate/shared_position_test.h"
#include "apmap/locate/site_prior.h"
#include "apmap/radio/band.h"

namespace apmap::locate {
namespace {

void SetPoint(ApResult& r, const PointEstimate& p, Method method) {
  r.has_position = p.ok;
  if (!p.ok) return;
  r.x_m = p.x_m;
  r.y_m = p.y_m;
  r.method = method;
}

void Fallback(ApResult& r, std::span<const Reading> m, std::string note) {
  SetPoint(r, StrongestSample(m), Method::kStrongest);
  r.flags |= kFlagFallback;
  r.note = std::move(note);
  r.a_m2 = r.area95_m2 = r.r95_m = kNoValue;
}

// The joint estimate into r (shared by single BSSIDs and merged groups).
void SetJoint(ApResult& r, JointEstimate est, std::span<const Reading> m, bool keep_grid) {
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
  r.method = Method::kJoint;
  r.a_m2 = est.a_m2;
  r.area95_m2 = est.area95_m2;
  r.r95_m = est.r95_m;
  r.c_dbm = est.c_dbm;
  r.n = est.n;
}

}  // namespace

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
  return LocateOne(ToReadings(measurements), settings, misses);
}

ApResult LocateOne(std::span<const Reading> measurements, const LocateSettings& settings,
                   std::span<const MissPoint> misses) {
  ApResult r;
  r.n_meas = measurements.size();
  if (measurements.empty()) {
    r.flags |= kFlagNoEstimate;
    return r;
  }
  if (settings.keep_grids) r.used.assign(measurements.begin(), measurements.end());
  // (field falls back on its own: field_method.h)
  if (IsGridMethod(settings.method) &&
      static_cast<int>(measurements.size()) < settings.min_measurements) {
    Fallback(r, measurements, "too few measurements");
    return r;
  }
  switch (settings.method) {
    case Method::kStrongest:
      SetPoint(r, StrongestSample(measurements), Method::kStrongest);
      break;
    case Method::kCentroid:
      SetPoint(r, WeightedCentroid(measurements), Method::kCentroid);
      break;
    case Method::kTopCentroid:
      SetPoint(r, TopWeightedCentroid(measurements, 10), Method::kTopCentroid);
      break;
    case Method::kBbox:
      SetPoint(r, BoundingBoxCentre(measurements), Method::kBbox);
      break;
    case Method::kThesis:
    case Method::kLogLikelihood: {
      GridEstimatorSettings g = settings.grid;
      g.rings.fusion = settings.method == Method::kThesis ? Fusion::kSum : Fusion::kLogLikelihood;
      g.keep_grid = settings.keep_grids;
      GridEstimate est = EstimateOnGrid(measurements, g);
      if (!est.ok) {
        Fallback(r, measurements, est.reason);
        break;
      }
      r.has_position = true;
      r.x_m = est.x_m;
      r.y_m = est.y_m;
      r.method = settings.method;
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
      r.method = f.fallback ? Method::kTopCentroid : Method::kField;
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

// LocateAccessPoints' work: the jobs, their units, and one pass over them with given
// settings per job (the site prior runs two passes).
class Passes {
 public:
  Passes(std::vector<Job> jobs, const LocateSettings& settings,
         const std::function<void(std::size_t, std::size_t)>& progress, std::size_t total_passes)
      : jobs_(std::move(jobs)), settings_(settings), progress_(progress) {
    threads_ = settings.threads > 0 ? static_cast<unsigned>(settings.threads)
                                    : std::max(1u, std::thread::hardware_concurrency());
    total_ = jobs_.size() * total_passes;
    for (const Job& job : jobs_) usable_total_ += job.own.size();
    std::vector<std::vector<std::size_t>> groups;
    if (settings.method == Method::kJoint && settings.merge_bssids.enabled) {
      std::vector<BssidSummary> summaries;
      for (const Job& job : jobs_) summaries.push_back(SummaryOf(job));
      groups = GroupDualBand(summaries, settings.merge_bssids);
    }
    units_ = WorkUnits(jobs_, std::move(groups));
  }

  const std::vector<Job>& jobs() const { return jobs_; }

  // settings_of(k): the settings for job k; use_groups: fit a unit's BSSIDs jointly.
  std::vector<ApResult> Run(const std::function<LocateSettings(std::size_t)>& settings_of,
                            bool use_groups) {
    std::vector<ApResult> results(jobs_.size());
    ParallelFor(units_.size(), static_cast<int>(threads_), [&](std::size_t u) {
      const std::vector<std::size_t>& unit = units_[u];
      if (unit.size() == 1 || !use_groups) {
        for (std::size_t k : unit) results[k] = Single(k, settings_of(k));
      } else {
        RunGroup(unit, settings_of, results);
      }
      Report(unit.size());
    });
    return results;
  }

 private:
  void Report(std::size_t count) {
    if (!progress_) return;
    std::lock_guard<std::mutex> lock(progress_mutex_);
    done_ += count;
    progress_(done_, total_);
  }

  void Finish(ApResult& r, const Job& job) const {
    r.bssid = job.bssid;
    r.ssid = job.ssid;
    r.floor = job.floor;
    r.has_floor = job.has_floor;
    r.flags |= HygieneFlags(job.own, r.bssid, settings_.hygiene);
    if (job.bad_rssi) r.flags |= kFlagBadRssi;
    if (job.multi_floor) r.flags |= kFlagMultiFloor;
  }

  ApResult Single(std::size_t k, LocateSettings s) const {
    // A large AP (or a job of fewer APs than threads) shares its grid between all threads;
    // EstimateOnGrid itself starts none for small grids, and results do not depend on it.
    const bool large = units_.size() < threads_ || jobs_[k].own.size() * threads_ >= usable_total_;
    s.grid.threads = large ? static_cast<int>(threads_) : 1;
    ApResult r = LocateOne(jobs_[k].own, s, jobs_[k].misses);
    Finish(r, jobs_[k]);
    return r;
  }

  // The BSSIDs of one physical AP: one shared fit when the likelihood-ratio test accepts it
  // (shared_position_test.h), else each on its own, as if not merged.
  void RunGroup(const std::vector<std::size_t>& unit,
                const std::function<LocateSettings(std::size_t)>& settings_of,
                std::vector<ApResult>& results) const {
    // Each member carries its own prior on C (its band's site prior, or the settings' own, or
    // none), so the unit's settings hold none.
    LocateSettings s = settings_of(unit.front());
    s.joint.c_prior_dbm = kNoValue;
    std::vector<JointGroup> members;
    for (std::size_t k : unit) {
      const JointSettings& own = settings_of(k).joint;
      members.push_back({jobs_[k].own, jobs_[k].misses, own.c_prior_dbm, own.c_prior_std_db});
    }
    const JointEstimate est = EstimateJoint(members, s.joint, s.keep_grids);
    // Members the shared fit left out (too few bins of their own) are located alone; the test
    // compares the shared fit with the fitted members' own fits.
    std::vector<std::size_t> fitted;
    for (std::size_t g = 0; g < unit.size(); ++g) {
      if (est.ok && std::isfinite(est.group_c_dbm[g])) {
        fitted.push_back(g);
      } else {
        results[unit[g]] = Single(unit[g], settings_of(unit[g]));
      }
    }
    std::vector<JointEstimate> alone;
    for (std::size_t g : fitted) {
      alone.push_back(EstimateJoint(std::span<const JointGroup>(&members[g], 1), s.joint, false));
    }
    if (fitted.size() < 2 || est.ill_conditioned ||
        !SharedPositionFits(est, alone, s.joint.min_points)) {
      for (std::size_t g : fitted) results[unit[g]] = Single(unit[g], settings_of(unit[g]));
      return;
    }
    for (std::size_t g : fitted) {
      const Job& job = jobs_[unit[g]];
      ApResult r;
      r.n_meas = job.own.size();
      if (s.keep_grids) r.used.assign(job.own.begin(), job.own.end());
      SetJoint(r, est, job.own, s.keep_grids);
      r.c_dbm = est.group_c_dbm[g];
      r.n = est.group_n[g];
      r.flags |= kFlagMerged;
      std::string others;
      for (std::size_t h : fitted) {
        if (h != g) others += (others.empty() ? "" : " ") + jobs_[unit[h]].bssid;
      }
      r.note = "one AP with " + others;
      Finish(r, job);
      results[unit[g]] = std::move(r);
    }
  }

  std::vector<Job> jobs_;
  const LocateSettings& settings_;
  const std::function<void(std::size_t, std::size_t)>& progress_;
  std::vector<std::vector<std::size_t>> units_;
  unsigned threads_ = 1;
  std::size_t total_ = 0, usable_total_ = 0, done_ = 0;
  std::mutex progress_mutex_;
};

// Step 1: one job per BSSID of the grouped input (`_nomap` ones counted and dropped); the
// input's readings move into the jobs.
std::vector<Job> MakeJobs(BssidReadings& input, const LocateSettings& settings,
                          LocateSummary& summary) {
  summary.measurements_in = input.rows();
  summary.measurements_unusable = input.unusable();
  std::vector<Job> jobs;
  for (auto& [bssid, g] : input.groups()) {
    if (settings.hygiene.skip_nomap && IsNomapSsid(g.ssid)) {
      ++summary.aps_nomap;
      g.usable = ReadingBuffer();
      continue;
    }
    jobs.push_back(MakeJob(bssid, g.ssid, std::move(g.usable), g.bad_rssi, input.tables()));
  }
  return jobs;
}

// Step 2 (negative information): every job's misses, and the receiver floor if not set.
void AddMisses(std::vector<Job>& jobs, const LocateSettings& settings, LocateSettings& base) {
  ScanCoverage coverage(settings.miss_cell_m);
  std::size_t total = 0;
  for (const Job& job : jobs) {
    coverage.Add(job.own, job.floor);
    total += job.own.size();
  }
  if (!std::isfinite(base.joint.miss_floor_dbm)) {
    std::vector<double> rssi_dbm;  // 8 bytes a reading, not a copy of the readings
    rssi_dbm.reserve(total);
    for (const Job& job : jobs) {
      for (const Reading& r : job.own) rssi_dbm.push_back(r.rssi_dbm);
    }
    base.joint.miss_floor_dbm = ReceiverFloorDbm(std::move(rssi_dbm));
  }
  for (Job& job : jobs) {
    job.misses =
        coverage.MissesOf(job.own, job.floor, settings.joint.margin_m, settings.max_misses);
  }
}

// Steps 2–4 on the jobs of step 1.
LocateSummary LocateJobs(std::vector<Job> jobs, LocateSummary summary,
                         const LocateSettings& settings,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  LocateSettings base = settings;
  if (UsesJoint(settings.method) && settings.joint.negative_information) {
    AddMisses(jobs, settings, base);
  }
  // The site prior needs a first pass of every AP without it: progress counts both passes.
  const bool site_pass = UsesJoint(settings.method) && settings.site_prior;
  Passes passes(std::move(jobs), settings, progress, site_pass ? 2 : 1);
  if (!site_pass) {
    summary.aps = passes.Run([&](std::size_t) { return base; }, true);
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
  const std::vector<ApResult> pass1 = passes.Run([&](std::size_t) { return first; }, false);
  std::vector<double> freqs;
  for (const Job& job : passes.jobs()) freqs.push_back(job.freq_mhz);
  summary.site_c_prior_dbm = SitePathLossPriors(pass1, freqs, settings.site_prior_min_aps);
  summary.aps = passes.Run(
      [&](std::size_t k) {
        LocateSettings s = base;
        const auto it = summary.site_c_prior_dbm.find(radio::RadioBand(passes.jobs()[k].freq_mhz));
        if (it != summary.site_c_prior_dbm.end()) {
          s.joint.c_prior_dbm = it->second;
          s.joint.c_prior_std_db = settings.site_c_prior_std_db;
        }
        return s;
      },
      true);
  return summary;
}

}  // namespace

LocateSummary LocateAccessPoints(BssidReadings&& input, const LocateSettings& settings,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  settings.Validate();
  LocateSummary summary;
  std::vector<Job> jobs = MakeJobs(input, settings, summary);
  input = BssidReadings();  // its groups are empty now; the tables go too
  return LocateJobs(std::move(jobs), std::move(summary), settings, progress);
}

LocateSummary LocateAccessPoints(std::span<const Measurement> measurements,
                                 const LocateSettings& settings,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  BssidReadings input;
  for (const Measurement& m : measurements) input.Add(m);
  return LocateAccessPoints(std::move(input), settings, progress);
}

}  // namespace apmap::locate
