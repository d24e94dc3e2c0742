// apmap worker: a re-estimation worker on the PostgreSQL store (issue 11; docs/server.md,
// "PostgreSQL and workers"). Thin: open the store, run the server's MapWorker (the same job path
// `apmap serve` runs) in a loop until SIGINT/SIGTERM, or with --once until no job is left.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>

#include "apmap/server/map_worker.h"
#include "apmap/storage/postgres_store.h"
#include "apmap/storage/sqlite_store.h"  // KnownSchemaVersion
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"

namespace apmap::cli {
namespace {

struct WorkerOptions {
  std::string postgres, owner;
  bool once = false;
  server::WorkerSettings worker;
};

std::string DefaultOwner() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) name[0] = '\0';
  return "worker@" + std::string(name[0] != '\0' ? name : "localhost") + ":" +
         std::to_string(getpid());
}

// Waits up to seconds for SIGINT or SIGTERM (blocked, taken synchronously: no signal handler).
// true: a signal came.
bool WaitForSignal(const sigset_t& signals, double seconds) {
  timespec timeout{};
  timeout.tv_sec = static_cast<time_t>(seconds);
  timeout.tv_nsec = static_cast<long>((seconds - std::floor(seconds)) * 1e9);
  return sigtimedwait(&signals, nullptr, &timeout) > 0;
}

void RunWorker(WorkerOptions o) {
  if (!storage::PostgresAvailable()) {
    throw CommandError(
        "--postgres: this apmap was built without PostgreSQL support (install libpqxx-dev and "
        "reconfigure)",
        2);
  }
  o.worker.owner = o.owner.empty() ? DefaultOwner() : o.owner;
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigprocmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<storage::Store> store;
  try {
    store = storage::OpenPostgresStore(o.postgres, {.connections = 1});
  } catch (const storage::StoreError& e) {
    throw CommandError(e.what(), 1);
  }
  std::cerr << "apmap worker: " << o.worker.owner << " (schema version "
            << storage::KnownSchemaVersion() << ", lease " << o.worker.lease_s << " s)\n";
  server::MapWorker worker(*store, o.worker, [](const std::string& site) {
    std::cerr << "apmap worker: published the map of site " << site << '\n';
  });
  std::size_t published = 0;
  for (;;) {
    std::size_t n = 0;
    try {
      n = worker.RunOnce();
    } catch (const std::exception& e) {
      if (o.once) throw CommandError(std::string("worker: ") + e.what(), 1);
      std::cerr << "apmap worker: " << e.what() << " (retrying)\n";
    }
    published += n;
    if (n > 0) continue;  // more may have arrived meanwhile
    // --once: done when no job is pending at all (another worker's leased jobs are waited for:
    // it may have crashed, and then its lease expires and they are ours).
    if (o.once && store->SitesWithPendingJobs().empty()) break;
    if (WaitForSignal(signals, o.worker.poll_s)) break;
  }
  std::cerr << "apmap worker: stopped after " << published << " published maps\n";
}

}  // namespace

void RegisterWorkerCommand(CLI::App& app) {
  auto o = std::make_shared<WorkerOptions>();
  CLI::App* cmd = app.add_subcommand(
      "worker", "Re-estimate the AP maps of a PostgreSQL store (run on any number of hosts)");
  cmd->add_option("--postgres", o->postgres,
                  "libpq conninfo, e.g. 'host=/run/postgresql dbname=apmap'")
      ->required();
  cmd->add_flag("--once", o->once, "exit when no job is left instead of waiting for more");
  cmd->add_option("--lease", o->worker.lease_s,
                  "job lease, s: longer than one site's re-estimation; a crashed worker's jobs "
                  "are reclaimed after it")
      ->check(InRange(1.0, 86400.0, "s"))
      ->capture_default_str();
  cmd->add_option("--poll", o->worker.poll_s, "idle wait between looks at the store, s")
      ->check(InRange(0.01, 3600.0, "s"))
      ->capture_default_str();
  cmd->add_option("--owner", o->owner,
                  "lease owner name, unique per worker (default worker@HOST:PID)");
  cmd->add_option("--locate-threads", o->worker.locate_threads,
                  "re-estimation threads (0: all cores)")
      ->check(InRange(0, 1024));
  cmd->callback([o]() { RunWorker(*o); });
}

}  // namespace apmap::cli
