// The default Store (store.h): one SQLite file.
//
// Durability rests on SQLite's write-ahead log with synchronous=FULL: COMMIT returns only after
// the WAL has been fsync'ed, so a batch acknowledged after AddBatch returned survives a kill -9
// or a power cut (https://sqlite.org/wal.html, https://sqlite.org/pragma.html#pragma_synchronous).
// One writer connection (a mutex serialises writers) runs short BEGIN IMMEDIATE transactions,
// so a writer never has to upgrade a read lock and never deadlocks; a pool of reader
// connections reads in parallel with it and with each other (WAL readers see the last commit).
// Foreign keys are on; CHECK constraints of migrations.h guard every row.
//
// Open applies the migrations the file does not have yet (PRAGMA user_version) in one
// transaction, so a fresh file and an older one end up with the same schema; a file from a
// newer apmap (user_version beyond the known migrations) is refused.
#pragma once

#include <filesystem>
#include <memory>

#include "apmap/storage/store.h"

namespace apmap::storage {

struct SqliteStoreOptions {
  int readers = 4;               // reader connections, ≥ 1 (about the HTTP thread count)
  int busy_timeout_ms = 10'000;  // wait for another process's lock before failing, ms, ≥ 0
};

// Opens (creating when absent) and migrates the database file. Throws StoreError.
std::unique_ptr<Store> OpenSqliteStore(const std::filesystem::path& path,
                                       const SqliteStoreOptions& options = {});

// The schema version of a database file (PRAGMA user_version) and how many migrations this
// build knows: for tests and `apmap serve`'s start message.
int SqliteSchemaVersion(const std::filesystem::path& path);
int KnownSchemaVersion();

}  // namespace apmap::storage
