#include "apmap/server/map_worker.h"

#include <algorithm>
#include <chrono>
#include <iostream>

#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/moved_ap.h"

namespace apmap::server {

double UnixNowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

MapWorker::MapWorker(storage::Store& store, WorkerSettings settings,
                     std::function<void(const std::string&)> on_publish)
    : store_(store), settings_(std::move(settings)), on_publish_(std::move(on_publish)) {}

MapWorker::~MapWorker() { Stop(); }

namespace {

template <class T>
std::vector<T> Kept(const std::vector<T>& values, const std::vector<unsigned char>& keep) {
  std::vector<T> out;
  out.reserve(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (keep[k] != 0) out.push_back(values[k]);
  }
  return out;
}

}  // namespace

std::size_t MapWorker::RunOnce() {
  std::size_t published = 0;
  for (const std::string& site : store_.SitesWithPendingJobs()) {
    const double now_s = settings_.clock ? settings_.clock() : UnixNowS();
    const std::vector<storage::ClaimedJob> jobs =
        store_.ClaimJobs(site, settings_.owner, now_s, settings_.lease_s);
    if (jobs.empty()) continue;  // another worker holds them
    const storage::SiteRows rows = store_.SiteMeasurementRows(site);
    const std::vector<locate::ApBlock> blocks = store_.ApBlocks(site);
    locate::LocateSettings s;  // `apmap locate`'s defaults (see the header)
    s.threads = settings_.locate_threads;
    // 1. Readings of places a moved AP has left are not used at all.
    std::vector<unsigned char> use =
        locate::NotForgotten(rows.measurements, rows.batch_ids, blocks);
    // 2. The poisoning guard on the others.
    locate::ConsensusResult consensus;
    if (settings_.consensus) {
      consensus = locate::CheckContributorConsensus(Kept(rows.measurements, use),
                                                    Kept(rows.contributor_ids, use), s,
                                                    settings_.consensus_settings);
      for (std::size_t k = 0, j = 0; k < use.size(); ++k) {
        if (use[k] != 0) use[k] = consensus.keep[j++];
      }
    }
    // 3. The moved-AP rule on what is left; then the map from the readings that remain.
    const locate::MovedApResult moved = locate::ApplyMovedApRule(
        rows.measurements, rows.batch_ids, rows.received_s, use, blocks, now_s, settings_.moved);
    const bool all =
        std::all_of(moved.keep.begin(), moved.keep.end(), [](unsigned char k) { return k != 0; });
    locate::LocateSummary summary = locate::LocateAccessPoints(
        all ? rows.measurements : Kept(rows.measurements, moved.keep), s);
    locate::MarkOutvoted(summary.aps, consensus.aps);
    summary.aps.insert(summary.aps.end(), moved.blocked.begin(), moved.blocked.end());
    std::stable_sort(
        summary.aps.begin(), summary.aps.end(),
        [](const locate::ApResult& a, const locate::ApResult& b) { return a.bssid < b.bssid; });
    store_.PublishMap(site, formats::ToApRecords(summary.aps), settings_.owner, jobs, moved.blocks);
    ++published;
    if (on_publish_) on_publish_(site);
  }
  return published;
}

void MapWorker::Start() {
  {
    std::lock_guard lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this] { Loop(); });
}

void MapWorker::Stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MapWorker::Wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  cv_.notify_all();
}

void MapWorker::Loop() {
  for (;;) {
    std::size_t published = 0;
    try {
      published = RunOnce();
    } catch (const std::exception& e) {
      std::cerr << "apmap serve: worker: " << e.what() << '\n';
    }
    std::unique_lock lock(mutex_);
    if (stop_) return;
    if (published > 0) continue;  // more may have arrived meanwhile
    cv_.wait_for(lock, std::chrono::duration<double>(settings_.poll_s),
                 [this] { return stop_ || woken_; });
    woken_ = false;
    if (stop_) return;
  }
}

}  // namespace apmap::server
