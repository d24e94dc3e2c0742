// The scale-out Store (store.h) on PostgreSQL ≥ 13 (Debian 12: 15) through libpqxx 6.4.
//
// Schema: the migrations of migrations.h in the PostgreSQL dialect (MigrationSql), so both stores
// have one schema with the same CHECK constraints. The number applied is kept in the table
// schema_migrations (version, applied_s), one row per migration; the missing migrations and
// their rows are applied in one transaction (PostgreSQL DDL is transactional), under a
// transaction-scoped advisory lock, so concurrent starts (several `apmap worker` hosts at once)
// apply each migration exactly once. A database from a newer apmap is
// refused.
//
// Durability: every session sets synchronous_commit = on, so COMMIT returns only after the WAL
// record is flushed to disk (https://www.postgresql.org/docs/15/wal-async-commit.html); an
// acknowledged batch survives a crash of the server or of the database host.
//
// Concurrency, in short READ COMMITTED transactions (one per call, from a pool of connections):
// * Idempotency: INSERT … ON CONFLICT (contributor_id, idempotency_key) DO NOTHING on the UNIQUE
//   constraint; a second transaction with the same key waits for the first to commit, then finds
//   the first batch and returns it (replayed) without storing anything.
// * Claiming: a worker locks the site row with FOR NO KEY UPDATE SKIP LOCKED (a site another
//   worker is claiming right now is skipped, not waited for; ingest's foreign-key locks do not
//   conflict with it), refuses a site on which another owner holds an unexpired lease, and
//   takes the free or expired jobs with SELECT … FOR UPDATE SKIP LOCKED (a job row being
//   re-dirtied by a batch at this instant is left for the next round).
//   So a site is re-estimated by one worker at a time and published maps follow each other in
//   the order of their snapshots: N workers give the map one gives.
// * Leases: a batch that dirties a leased job bumps its generation but keeps the lease (unlike
//   SqliteStore, which has one worker and frees it): the holder's PublishMap completes the jobs
//   whose generation is unchanged and frees the others for the next round. PublishMap by an
//   owner that no longer holds every job it claimed (its lease expired and another worker
//   reclaimed the site) changes nothing: a job is finished only by its lease holder, and a
//   stale map never overwrites a newer one. Lease times are the callers' clocks (now_s), so
//   worker hosts need synchronised clocks (NTP) to well within the lease.
#pragma once

#include <memory>
#include <string>

#include "apmap/storage/store.h"

namespace apmap::storage {

struct PostgresStoreOptions {
  int connections = 4;  // pooled sessions, ≥ 1 (about the HTTP thread count)
};

// Whether this build has the PostgreSQL store (libpqxx found at configure time).
bool PostgresAvailable();

// Connects (conninfo: libpq's "host=/run/postgresql dbname=apmap" or a postgresql:// URI) and
// migrates. Throws StoreError (also when PostgresAvailable() is false).
std::unique_ptr<Store> OpenPostgresStore(const std::string& conninfo,
                                         const PostgresStoreOptions& options = {});

// The number of migrations applied to the database (for tests and start messages).
int PostgresSchemaVersion(const std::string& conninfo);

}  // namespace apmap::storage
