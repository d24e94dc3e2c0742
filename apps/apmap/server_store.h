// The server's store from the command line: --db FILE (SQLite, the default) or --postgres
// CONNINFO (scale-out; docs/server.md, "PostgreSQL and workers"), exactly one of them.
#pragma once

#include <memory>
#include <string>

#include "apmap/storage/store.h"

namespace apmap::cli {

// postgres_sessions: PostgreSQL connections in the store's pool (about the HTTP threads + the
// worker), ≥ 1. Throws CommandError: exit 2 for neither or both given, or --postgres in a build
// without PostgreSQL support; exit 1 when the store cannot be opened.
std::unique_ptr<storage::Store> OpenServerStore(const std::string& db, const std::string& postgres,
                                                int postgres_sessions = 4);

}  // namespace apmap::cli
