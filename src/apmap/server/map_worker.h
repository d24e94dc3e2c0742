// The re-estimation worker (issue 11, "Jobs"): a committed batch marks its BSSIDs dirty in the
// store; the worker claims a site's dirty BSSIDs with a lease, re-estimates the site's AP map
// from ALL its stored measurements with `apmap locate`'s defaults (locate::LocateSettings{} is
// what `apmap locate` runs without options: method field, 0.5 m cells, 30 m margin, site
// prior on) and publishes the map, completing the claimed jobs, in one transaction.
//
// Why the whole site and not only the dirty APs: the default method couples a site's APs —
// the site prior is the median C of all well-fitted APs, and dual-band BSSIDs of one physical
// AP share one fit — so one AP's estimate depends on the others' measurements. Re-estimating
// only the dirty ones would drift from `apmap locate`; re-estimating the site makes the served
// map equal to `apmap locate` on the stored measurements whenever no job is pending (tested:
// tests/server). The dirty marks still bound the work: sites without dirty BSSIDs are not
// touched, and a burst of batches is one re-estimation.
//
// Poisoning (issue 11, Privacy): before locating, the contributors' readings are checked
// against each other (locate/contributor_consensus.h): a contributor whose own estimate of an
// AP is far from the other contributors' consensus has its readings of that AP left out (and
// of every AP, when it is outvoted on most of them); those APs are flagged `outvoted`. With
// fewer than three contributors per AP, or when nobody disagrees, nothing is left out and the
// served map is exactly `apmap locate` on the stored measurements.
//
// Moved APs (ichnaea's blocklist, locate/moved_ap.h): readings of one BSSID spread beyond
// 250 m block it for 48 h (long-term after repeated moves); what was stored of it is
// forgotten and it is served without a position, flagged `moved`, until readings after the
// block give it a new one. The block state is stored with the map (Store::PublishMap).
//
// A worker that dies keeps its lease until lease_s has passed; then any worker claims the jobs
// again. A batch that dirties a BSSID during a re-estimation resets its lease and bumps its
// generation, so that job stays pending and the next round includes the batch.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "apmap/locate/contributor_consensus.h"
#include "apmap/locate/moved_ap.h"
#include "apmap/storage/store.h"

namespace apmap::server {

struct WorkerSettings {
  std::string owner = "serve";  // lease owner name, unique per worker process
  double lease_s = 600.0;       // > a site's re-estimation time, s
  double poll_s = 2.0;          // idle wait between looks at the store, s (Wake() cuts it short)
  int locate_threads = 0;       // LocateSettings::threads (0: all cores)
  bool consensus = true;        // the poisoning guard (off: every reading counts, tests only)
  locate::ConsensusSettings consensus_settings{};
  locate::MovedApSettings moved{};     // ichnaea's moved-AP rule (locate/moved_ap.h)
  std::function<double()> clock = {};  // Unix s for leases and blocks; empty: system clock
};

class MapWorker {
 public:
  // on_publish(site) is called after a site's map was published (e.g. to drop a cache).
  MapWorker(storage::Store& store, WorkerSettings settings,
            std::function<void(const std::string&)> on_publish = {});
  ~MapWorker();
  MapWorker(const MapWorker&) = delete;
  MapWorker& operator=(const MapWorker&) = delete;

  // One pass: every site with claimable jobs is re-estimated. Returns the sites published.
  // Throws what the store or the estimator throws (the claimed leases then expire).
  std::size_t RunOnce();

  // A background thread calling RunOnce until Stop (errors are printed to stderr and retried
  // after poll_s).
  void Start();
  void Stop();
  void Wake();

 private:
  void Loop();
  storage::Store& store_;
  WorkerSettings settings_;
  std::function<void(const std::string&)> on_publish_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool woken_ = false;
};

double UnixNowS();

}  // namespace apmap::server
