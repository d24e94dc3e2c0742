#include "apmap/storage/sqlite_store.h"

#include <sqlite3.h>

#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "apmap/storage/migrations.h"

namespace apmap::storage {
namespace {

// One prepared statement; finalised on destruction. Binding is 1-based as in SQLite.
class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
        SQLITE_OK) {
      throw StoreError("sqlite: prepare failed: " + std::string(sqlite3_errmsg(db)) +
                       " in: " + std::string(sql.substr(0, 80)));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, std::string_view text) {
    Check(
        sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& Bind(int i, std::int64_t v) {
    Check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  Statement& Bind(int i, double v) {
    Check(std::isfinite(v) ? sqlite3_bind_double(stmt_, i, v) : sqlite3_bind_null(stmt_, i));
    return *this;
  }
  Statement& BindNull(int i) {
    Check(sqlite3_bind_null(stmt_, i));
    return *this;
  }
  // true: a row is available; false: done.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw StoreError("sqlite: " + std::string(sqlite3_errmsg(db_)));
  }
  void Run() {
    while (Step()) {
    }
    Reset();
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  double Real(int col) const {
    return sqlite3_column_type(stmt_, col) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                          : sqlite3_column_double(stmt_, col);
  }
  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string Text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p == nullptr ? std::string()
                        : std::string(reinterpret_cast<const char*>(p),
                                      static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)));
  }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) throw StoreError("sqlite: bind: " + std::string(sqlite3_errmsg(db_)));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

void Exec(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message != nullptr ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    throw StoreError("sqlite: " + text);
  }
}

struct Connection {
  sqlite3* db = nullptr;
  Connection() = default;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() { sqlite3_close_v2(db); }
};

std::unique_ptr<Connection> OpenConnection(const std::filesystem::path& path, bool read_only,
                                           int busy_timeout_ms) {
  auto c = std::make_unique<Connection>();
  const int flags =
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
      SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &c->db, flags, nullptr) != SQLITE_OK) {
    throw StoreError(path.string() + ": cannot open the database: " +
                     (c->db != nullptr ? sqlite3_errmsg(c->db) : "out of memory"));
  }
  sqlite3_busy_timeout(c->db, busy_timeout_ms);
  sqlite3_extended_result_codes(c->db, 1);
  Exec(c->db, "PRAGMA foreign_keys = ON");
  return c;
}

// Rolls back unless committed (an exception leaves nothing behind).
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { Exec(db_, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    Exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

int UserVersion(sqlite3* db) {
  Statement s(db, "PRAGMA user_version");
  return s.Step() ? static_cast<int>(s.Int(0)) : 0;
}

void Migrate(sqlite3* db, const std::filesystem::path& path) {
  Transaction tx(db);
  const int have = UserVersion(db);
  const auto migrations = Migrations();
  const int known = static_cast<int>(migrations.size());
  if (have > known) {
    throw StoreError(path.string() + ": schema version " + std::to_string(have) +
                     " is newer than this apmap knows (" + std::to_string(known) + ")");
  }
  for (int k = have; k < known; ++k) {
    Exec(db, MigrationSql(migrations[static_cast<std::size_t>(k)], SqlDialect::kSqlite));
  }
  if (have != known) Exec(db, "PRAGMA user_version = " + std::to_string(known));
  tx.Commit();
}

void BindFloor(Statement& s, int i, bool has_floor, int floor) {
  if (has_floor) {
    s.Bind(i, static_cast<std::int64_t>(floor));
  } else {
    s.BindNull(i);
  }
}

void MarkDirty(sqlite3* db, std::string_view site_id, const std::set<std::string>& bssids) {
  Statement s(db,
              "INSERT INTO jobs (site_id, bssid, generation) VALUES (?1, ?2, 1) "
              "ON CONFLICT (site_id, bssid) DO UPDATE SET generation = jobs.generation + 1, "
              "lease_owner = NULL, lease_until_s = NULL");
  for (const std::string& b : bssids) {
    s.Bind(1, site_id).Bind(2, b);
    s.Run();
  }
}

class SqliteStore final : public Store {
 public:
  SqliteStore(const std::filesystem::path& path, const SqliteStoreOptions& options) : path_(path) {
    if (options.readers < 1 || options.busy_timeout_ms < 0) {
      throw StoreError("SqliteStoreOptions: readers >= 1 and busy_timeout_ms >= 0 required");
    }
    writer_ = OpenConnection(path, false, options.busy_timeout_ms);
    {
      Statement wal(writer_->db, "PRAGMA journal_mode = WAL");
      if (!wal.Step() || wal.Text(0) != "wal") {
        throw StoreError(path.string() + ": the database cannot use write-ahead logging");
      }
    }
    Exec(writer_->db, "PRAGMA synchronous = FULL");
    Migrate(writer_->db, path);
    for (int i = 0; i < options.readers; ++i) {
      auto c = OpenConnection(path, true, options.busy_timeout_ms);
      free_readers_.push_back(c.get());
      readers_.push_back(std::move(c));
    }
  }

  bool CreateSite(const Site& site) override {
    std::lock_guard lock(write_mutex_);
    Transaction tx(writer_->db);
    Statement s(writer_->db,
                "INSERT INTO sites (id, origin_lat_deg, origin_lon_deg, origin_height_m, "
                "rotation_deg, extent_m) VALUES (?1, ?2, ?3, ?4, ?5, ?6) "
                "ON CONFLICT (id) DO NOTHING RETURNING id");
    s.Bind(1, site.id)
        .Bind(2, site.origin_lat_deg)
        .Bind(3, site.origin_lon_deg)
        .Bind(4, site.origin_height_m)
        .Bind(5, site.rotation_deg)
        .Bind(6, site.extent_m);
    const bool created = s.Step();
    s.Reset();
    tx.Commit();
    return created;
  }

  std::optional<Site> FindSite(std::string_view id) override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT id, origin_lat_deg, origin_lon_deg, origin_height_m, rotation_deg, "
                "extent_m FROM sites WHERE id = ?1");
    s.Bind(1, id);
    if (!s.Step()) return std::nullopt;
    return SiteOf(s);
  }

  std::vector<Site> Sites() override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT id, origin_lat_deg, origin_lon_deg, origin_height_m, rotation_deg, "
                "extent_m FROM sites ORDER BY id");
    std::vector<Site> out;
    while (s.Step()) out.push_back(SiteOf(s));
    return out;
  }

  KeyInfo AddKey(std::string_view key_sha256_hex, std::string_view name, Role role,
                 double now_s) override {
    std::lock_guard lock(write_mutex_);
    Transaction tx(writer_->db);
    KeyInfo info;
    info.name = name;
    info.role = role;
    info.created_s = now_s;
    {
      Statement s(writer_->db,
                  "INSERT INTO contributors (name, created_s) VALUES (?1, ?2) RETURNING id");
      s.Bind(1, name).Bind(2, now_s);
      if (!s.Step()) throw StoreError("sqlite: no contributor id");
      info.contributor_id = s.Int(0);
    }
    {
      Statement s(writer_->db,
                  "INSERT INTO api_keys (key_sha256, contributor_id, name, role, created_s) "
                  "VALUES (?1, ?2, ?3, ?4, ?5) RETURNING id");
      s.Bind(1, key_sha256_hex)
          .Bind(2, info.contributor_id)
          .Bind(3, name)
          .Bind(4, RoleName(role))
          .Bind(5, now_s);
      if (!s.Step()) throw StoreError("sqlite: no key id");
      info.key_id = s.Int(0);
    }
    tx.Commit();
    return info;
  }

  std::optional<KeyInfo> FindKey(std::string_view key_sha256_hex) override {
    Reader r(*this);
    Statement s(r.db(), std::string(kKeyColumns) + " WHERE key_sha256 = ?1");
    s.Bind(1, key_sha256_hex);
    if (!s.Step()) return std::nullopt;
    return KeyOf(s);
  }

  std::vector<KeyInfo> Keys() override {
    Reader r(*this);
    Statement s(r.db(), std::string(kKeyColumns) + " ORDER BY id");
    std::vector<KeyInfo> out;
    while (s.Step()) out.push_back(KeyOf(s));
    return out;
  }

  std::optional<KeyInfo> RevokeKey(std::int64_t key_id, double now_s) override {
    std::lock_guard lock(write_mutex_);
    Transaction tx(writer_->db);
    {
      Statement s(writer_->db,
                  "UPDATE api_keys SET revoked_s = ?2 WHERE id = ?1 AND revoked_s IS NULL");
      s.Bind(1, key_id).Bind(2, now_s);
      s.Run();
    }
    std::optional<KeyInfo> key;
    {
      Statement s(writer_->db, std::string(kKeyColumns) + " WHERE id = ?1");
      s.Bind(1, key_id);
      if (s.Step()) key = KeyOf(s);
    }
    tx.Commit();
    return key;
  }

  bool ContributorExists(std::int64_t contributor_id) override {
    Reader r(*this);
    Statement s(r.db(), "SELECT 1 FROM contributors WHERE id = ?1");
    s.Bind(1, contributor_id);
    return s.Step();
  }

  BatchOutcome AddBatch(const NewBatch& b) override {
    std::lock_guard lock(write_mutex_);
    sqlite3* db = writer_->db;
    Transaction tx(db);
    BatchOutcome out;
    if (!b.idempotency_key.empty()) {
      Statement s(db,
                  "SELECT id, body_sha256, accepted, rejected, errors_json FROM batches "
                  "WHERE contributor_id = ?1 AND idempotency_key = ?2");
      s.Bind(1, b.contributor_id).Bind(2, b.idempotency_key);
      if (s.Step()) {
        out.batch_id = s.Int(0);
        out.idempotency_conflict = s.Text(1) != b.body_sha256;
        out.accepted = static_cast<std::size_t>(s.Int(2));
        out.rejected = static_cast<std::size_t>(s.Int(3));
        out.errors_json = s.Text(4);
        out.replayed = true;
        return out;  // the transaction rolls back: nothing was written
      }
    }
    {
      Statement s(db,
                  "INSERT INTO batches (site_id, contributor_id, idempotency_key, body_sha256, "
                  "accepted, rejected, errors_json, created_s) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8) RETURNING id");
      s.Bind(1, b.site_id).Bind(2, b.contributor_id);
      if (b.idempotency_key.empty()) {
        s.BindNull(3);
      } else {
        s.Bind(3, b.idempotency_key);
      }
      s.Bind(4, b.body_sha256)
          .Bind(5, static_cast<std::int64_t>(b.accepted.size()))
          .Bind(6, static_cast<std::int64_t>(b.rejected))
          .Bind(7, b.errors_json)
          .Bind(8, b.now_s);
      if (!s.Step()) throw StoreError("sqlite: no batch id");
      out.batch_id = s.Int(0);
    }
    std::set<std::string> bssids;
    {
      Statement s(db,
                  "INSERT INTO measurements (batch_id, site_id, contributor_id, t_s, bssid, "
                  "ssid, freq_mhz, rssi_dbm, x_m, y_m, e_m, floor, device) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
      for (const Measurement& m : b.accepted) {
        s.Bind(1, out.batch_id)
            .Bind(2, b.site_id)
            .Bind(3, b.contributor_id)
            .Bind(4, m.t_s)
            .Bind(5, m.bssid)
            .Bind(6, m.ssid)
            .Bind(7, m.freq_mhz)
            .Bind(8, m.rssi_dbm)
            .Bind(9, m.x_m)
            .Bind(10, m.y_m)
            .Bind(11, m.e_m);
        BindFloor(s, 12, m.has_floor, m.floor);
        s.Bind(13, m.device);
        s.Run();
        bssids.insert(m.bssid);
      }
    }
    MarkDirty(db, b.site_id, bssids);
    tx.Commit();
    out.accepted = b.accepted.size();
    out.rejected = b.rejected;
    out.errors_json = b.errors_json;
    return out;
  }

  std::optional<BatchInfo> FindBatch(std::string_view site_id, std::int64_t batch_id) override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT b.id, b.contributor_id, b.site_id, "
                "(SELECT COUNT(*) FROM measurements m WHERE m.batch_id = b.id), "
                "(SELECT COUNT(*) FROM jobs j WHERE j.site_id = b.site_id AND j.bssid IN "
                "  (SELECT DISTINCT m.bssid FROM measurements m WHERE m.batch_id = b.id)) "
                "FROM batches b WHERE b.id = ?1 AND b.site_id = ?2");
    s.Bind(1, batch_id).Bind(2, site_id);
    if (!s.Step()) return std::nullopt;
    BatchInfo info;
    info.batch_id = s.Int(0);
    info.contributor_id = s.Int(1);
    info.site_id = s.Text(2);
    info.measurements = static_cast<std::size_t>(s.Int(3));
    info.processed = s.Int(4) == 0;
    return info;
  }

  SiteRows SiteMeasurementRows(std::string_view site_id) override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT m.t_s, m.bssid, m.ssid, m.freq_mhz, m.rssi_dbm, m.x_m, m.y_m, m.e_m, "
                "m.floor, m.device, m.contributor_id, m.batch_id, b.created_s "
                "FROM measurements m JOIN batches b ON b.id = m.batch_id "
                "WHERE m.site_id = ?1 ORDER BY m.id");
    s.Bind(1, site_id);
    SiteRows out;
    while (s.Step()) {
      Measurement& m = out.measurements.emplace_back();
      m.t_s = s.Real(0);
      m.bssid = s.Text(1);
      m.ssid = s.Text(2);
      m.freq_mhz = s.Real(3);
      m.rssi_dbm = s.Real(4);
      m.x_m = s.Real(5);
      m.y_m = s.Real(6);
      m.e_m = s.Real(7);
      m.has_floor = !s.IsNull(8);
      m.floor = m.has_floor ? static_cast<int>(s.Int(8)) : 0;
      m.device = s.Text(9);
      out.contributor_ids.push_back(s.Int(10));
      out.batch_ids.push_back(s.Int(11));
      out.received_s.push_back(s.Real(12));
    }
    return out;
  }

  SiteStatus Status(std::string_view site_id) override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT (SELECT COUNT(*) FROM measurements WHERE site_id = ?1), "
                "(SELECT COUNT(*) FROM aps WHERE site_id = ?1), "
                "(SELECT COUNT(*) FROM jobs WHERE site_id = ?1), "
                "(SELECT COUNT(*) FROM batches WHERE site_id = ?1)");
    s.Bind(1, site_id);
    SiteStatus st;
    if (s.Step()) {
      st.measurements = static_cast<std::size_t>(s.Int(0));
      st.aps = static_cast<std::size_t>(s.Int(1));
      st.pending_jobs = static_cast<std::size_t>(s.Int(2));
      st.batches = static_cast<std::size_t>(s.Int(3));
    }
    return st;
  }

  EraseOutcome EraseContributor(std::int64_t contributor_id, double /*now_s*/) override {
    std::lock_guard lock(write_mutex_);
    sqlite3* db = writer_->db;
    Transaction tx(db);
    std::map<std::string, std::set<std::string>> touched;  // site -> BSSIDs
    {
      Statement s(db, "SELECT DISTINCT site_id, bssid FROM measurements WHERE contributor_id = ?1");
      s.Bind(1, contributor_id);
      while (s.Step()) touched[s.Text(0)].insert(s.Text(1));
    }
    for (const auto& [site, bssids] : touched) MarkDirty(db, site, bssids);
    EraseOutcome out;
    {
      Statement s(db, "DELETE FROM measurements WHERE contributor_id = ?1");
      s.Bind(1, contributor_id);
      s.Run();
      out.measurements = static_cast<std::size_t>(sqlite3_changes(db));
    }
    {
      Statement s(db, "DELETE FROM batches WHERE contributor_id = ?1");
      s.Bind(1, contributor_id);
      s.Run();
      out.batches = static_cast<std::size_t>(sqlite3_changes(db));
    }
    tx.Commit();
    return out;
  }

  std::vector<std::string> SitesWithPendingJobs() override {
    Reader r(*this);
    Statement s(r.db(), "SELECT DISTINCT site_id FROM jobs ORDER BY site_id");
    std::vector<std::string> out;
    while (s.Step()) out.push_back(s.Text(0));
    return out;
  }

  void ReleaseLeases(std::string_view owner) override {
    std::lock_guard lock(write_mutex_);
    Transaction tx(writer_->db);
    Statement s(writer_->db,
                "UPDATE jobs SET lease_owner = NULL, lease_until_s = NULL WHERE lease_owner = ?1");
    s.Bind(1, owner);
    s.Run();
    tx.Commit();
  }

  std::vector<ClaimedJob> ClaimJobs(std::string_view site_id, std::string_view owner, double now_s,
                                    double lease_s) override {
    std::lock_guard lock(write_mutex_);
    Transaction tx(writer_->db);
    Statement s(writer_->db,
                "UPDATE jobs SET lease_owner = ?2, lease_until_s = ?3 WHERE site_id = ?1 AND "
                "(lease_until_s IS NULL OR lease_until_s < ?4) RETURNING bssid, generation");
    s.Bind(1, site_id).Bind(2, owner).Bind(3, now_s + lease_s).Bind(4, now_s);
    std::vector<ClaimedJob> out;
    while (s.Step()) out.push_back({s.Text(0), s.Int(1)});
    s.Reset();
    tx.Commit();
    return out;
  }

  void PublishMap(std::string_view site_id, const std::vector<formats::ApRecord>& aps,
                  std::string_view owner, const std::vector<ClaimedJob>& jobs,
                  const std::vector<locate::ApBlock>& blocks) override {
    std::lock_guard lock(write_mutex_);
    sqlite3* db = writer_->db;
    Transaction tx(db);
    {
      Statement s(db, "DELETE FROM aps WHERE site_id = ?1");
      s.Bind(1, site_id);
      s.Run();
    }
    {
      Statement s(db,
                  "INSERT INTO aps (site_id, bssid, ssid, floor, x_m, y_m, method, a_m2, "
                  "area95_m2, r95_m, n_meas, flags, c_dbm, n, note) VALUES "
                  "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)");
      for (const formats::ApRecord& a : aps) {
        s.Bind(1, site_id).Bind(2, a.bssid).Bind(3, a.ssid);
        BindFloor(s, 4, a.has_floor, a.floor);
        s.Bind(5, a.x_m)
            .Bind(6, a.y_m)
            .Bind(7, a.method)
            .Bind(8, a.a_m2)
            .Bind(9, a.area95_m2)
            .Bind(10, a.r95_m)
            .Bind(11, static_cast<std::int64_t>(a.n_meas))
            .Bind(12, a.flags)
            .Bind(13, a.c_dbm)
            .Bind(14, a.n)
            .Bind(15, a.note);
        s.Run();
      }
    }
    {
      Statement s(db,
                  "INSERT INTO ap_blocks (site_id, bssid, block_count, block_first_s, "
                  "block_last_s, forget_through_batch) VALUES (?1, ?2, ?3, ?4, ?5, ?6) "
                  "ON CONFLICT (site_id, bssid) DO UPDATE SET block_count = excluded.block_count, "
                  "block_first_s = excluded.block_first_s, block_last_s = excluded.block_last_s, "
                  "forget_through_batch = excluded.forget_through_batch");
      for (const locate::ApBlock& b : blocks) {
        s.Bind(1, site_id)
            .Bind(2, b.bssid)
            .Bind(3, static_cast<std::int64_t>(b.block_count))
            .Bind(4, b.block_first_s)
            .Bind(5, b.block_last_s)
            .Bind(6, b.forget_through_batch);
        s.Run();
      }
    }
    {
      Statement s(db,
                  "DELETE FROM jobs WHERE site_id = ?1 AND bssid = ?2 AND generation = ?3 AND "
                  "lease_owner = ?4");
      for (const ClaimedJob& j : jobs) {
        s.Bind(1, site_id).Bind(2, j.bssid).Bind(3, j.generation).Bind(4, owner);
        s.Run();
      }
    }
    tx.Commit();
  }

  std::vector<locate::ApBlock> ApBlocks(std::string_view site_id) override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT bssid, block_count, block_first_s, block_last_s, forget_through_batch "
                "FROM ap_blocks WHERE site_id = ?1 ORDER BY bssid");
    s.Bind(1, site_id);
    std::vector<locate::ApBlock> out;
    while (s.Step()) {
      locate::ApBlock& b = out.emplace_back();
      b.bssid = s.Text(0);
      b.block_count = static_cast<int>(s.Int(1));
      b.block_first_s = s.Real(2);
      b.block_last_s = s.Real(3);
      b.forget_through_batch = s.Int(4);
    }
    return out;
  }

  std::vector<formats::ApRecord> Map(std::string_view site_id) override {
    Reader r(*this);
    Statement s(r.db(),
                "SELECT bssid, ssid, floor, x_m, y_m, method, a_m2, area95_m2, r95_m, n_meas, "
                "flags, c_dbm, n, note FROM aps WHERE site_id = ?1 ORDER BY bssid");
    s.Bind(1, site_id);
    std::vector<formats::ApRecord> out;
    while (s.Step()) {
      formats::ApRecord& a = out.emplace_back();
      a.bssid = s.Text(0);
      a.ssid = s.Text(1);
      a.has_floor = !s.IsNull(2);
      a.floor = a.has_floor ? static_cast<int>(s.Int(2)) : 0;
      a.x_m = s.Real(3);
      a.y_m = s.Real(4);
      a.method = s.Text(5);
      a.a_m2 = s.Real(6);
      a.area95_m2 = s.Real(7);
      a.r95_m = s.Real(8);
      a.n_meas = static_cast<std::size_t>(s.Int(9));
      a.flags = s.Text(10);
      a.c_dbm = s.Real(11);
      a.n = s.Real(12);
      a.note = s.Text(13);
    }
    return out;
  }

 private:
  // A reader connection checked out of the pool for one call.
  class Reader {
   public:
    explicit Reader(SqliteStore& store) : store_(store) {
      std::unique_lock lock(store_.pool_mutex_);
      store_.pool_cv_.wait(lock, [&] { return !store_.free_readers_.empty(); });
      connection_ = store_.free_readers_.back();
      store_.free_readers_.pop_back();
    }
    ~Reader() {
      {
        std::lock_guard lock(store_.pool_mutex_);
        store_.free_readers_.push_back(connection_);
      }
      store_.pool_cv_.notify_one();
    }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    sqlite3* db() const { return connection_->db; }

   private:
    SqliteStore& store_;
    Connection* connection_ = nullptr;
  };

  static constexpr std::string_view kKeyColumns =
      "SELECT id, contributor_id, name, role, created_s, revoked_s FROM api_keys";
  static KeyInfo KeyOf(const Statement& s) {
    KeyInfo k;
    k.key_id = s.Int(0);
    k.contributor_id = s.Int(1);
    k.name = s.Text(2);
    const std::optional<Role> role = RoleFromName(s.Text(3));
    if (!role) throw StoreError("sqlite: unknown role in api_keys");
    k.role = *role;
    k.created_s = s.Real(4);
    k.revoked_s = s.Real(5);
    return k;
  }

  static Site SiteOf(const Statement& s) {
    Site site;
    site.id = s.Text(0);
    site.origin_lat_deg = s.Real(1);
    site.origin_lon_deg = s.Real(2);
    site.origin_height_m = s.Real(3);
    site.rotation_deg = s.Real(4);
    site.extent_m = s.Real(5);
    return site;
  }

  std::filesystem::path path_;
  std::mutex write_mutex_;
  std::unique_ptr<Connection> writer_;
  std::mutex pool_mutex_;
  std::condition_variable pool_cv_;
  std::vector<std::unique_ptr<Connection>> readers_;
  std::vector<Connection*> free_readers_;
};

}  // namespace

std::unique_ptr<Store> OpenSqliteStore(const std::filesystem::path& path,
                                       const SqliteStoreOptions& options) {
  return std::make_unique<SqliteStore>(path, options);
}

int SqliteSchemaVersion(const std::filesystem::path& path) {
  auto c = OpenConnection(path, true, 1000);
  return UserVersion(c->db);
}

int KnownSchemaVersion() { return static_cast<int>(Migrations().size()); }

}  // namespace apmap::storage
