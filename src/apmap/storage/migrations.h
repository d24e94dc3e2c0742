// The schema of the server's store as numbered migrations, applied in order at start
// (SqliteStore: PRAGMA user_version holds the number applied; a PostgreSQL store keeps it in a
// table). Migration k (1-based) is kMigrations[k - 1]; a released migration is never edited,
// a change is a new one appended.
//
// Portability: the SQL is the common subset of SQLite ≥ 3.35 and PostgreSQL ≥ 13 (DOUBLE
// PRECISION, BIGINT, TEXT, CHECK, UNIQUE, ON CONFLICT … DO UPDATE, RETURNING), except the
// token {{ID}} for an auto-numbered primary key, which MigrationSql replaces per dialect.
// CHECK constraints are the last line of defence: the server validates rows before storing,
// so a CHECK failure is a server bug surfacing as a StoreError, not silent bad data.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace apmap::storage {

enum class SqlDialect { kSqlite, kPostgres };

// The migrations in order (each a script of ';'-separated statements).
std::span<const std::string_view> Migrations();

// Migration text with the dialect's tokens replaced.
std::string MigrationSql(std::string_view migration, SqlDialect dialect);

}  // namespace apmap::storage
