#include "server_store.h"

#include "apmap/storage/postgres_store.h"
#include "apmap/storage/sqlite_store.h"
#include "cli_common.h"

namespace apmap::cli {

std::unique_ptr<storage::Store> OpenServerStore(const std::string& db, const std::string& postgres,
                                                int postgres_sessions) {
  if (db.empty() && postgres.empty()) {
    throw CommandError("--db is required (or --postgres CONNINFO)", 2);
  }
  if (!db.empty() && !postgres.empty()) {
    throw CommandError("--db and --postgres: give one store, not both", 2);
  }
  if (db.empty() && !storage::PostgresAvailable()) {
    throw CommandError(
        "--postgres: this apmap was built without PostgreSQL support (install libpqxx-dev and "
        "reconfigure)",
        2);
  }
  try {
    if (!db.empty()) return storage::OpenSqliteStore(db);
    return storage::OpenPostgresStore(postgres, {.connections = postgres_sessions});
  } catch (const storage::StoreError& e) {
    throw CommandError(e.what(), 1);
  }
}

}  // namespace apmap::cli
