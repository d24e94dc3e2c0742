#include "apmap/server/map_worker.h"

#include <chrono>
#include <iostream>

#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/locate/ap_locator.h"

namespace apmap::server {

double UnixNowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

MapWorker::MapWorker(storage::Store& store, WorkerSettings settings,
                     std::function<void(const std::string&)> on_publish)
    : store_(store), settings_(std::move(settings)), on_publish_(std::move(on_publish)) {}

MapWorker::~MapWorker() { Stop(); }

std::size_t MapWorker::RunOnce() {
  std::size_t published = 0;
  for (const std::string& site : store_.SitesWithPendingJobs()) {
    const std::vector<storage::ClaimedJob> jobs =
        store_.ClaimJobs(site, settings_.owner, UnixNowS(), settings_.lease_s);
    if (jobs.empty()) continue;  // another worker holds them
    const storage::SiteRows rows = store_.SiteMeasurementRows(site);
    locate::LocateSettings s;  // `apmap locate`'s defaults (see the header)
    s.threads = settings_.locate_threads;
    locate::ConsensusResult consensus;
    if (settings_.consensus) {
      consensus = locate::CheckContributorConsensus(rows.measurements, rows.contributor_ids, s,
                                                    settings_.consensus_settings);
    }
    locate::LocateSummary summary =
        consensus.readings_left_out == 0
            ? locate::LocateAccessPoints(rows.measurements, s)
            : locate::LocateAccessPoints(
                  locate::KeptMeasurements(rows.measurements, consensus.keep), s);
    locate::MarkOutvoted(summary.aps, consensus.aps);
    store_.PublishMap(site, formats::ToApRecords(summary.aps), settings_.owner, jobs);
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
