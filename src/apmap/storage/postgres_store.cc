#include "apmap/storage/postgres_store.h"

#if defined(APMAP_HAVE_POSTGRES)

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <pqxx/pqxx>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "apmap/storage/migrations.h"

namespace apmap::storage {
namespace {

// pg_advisory_xact_lock key that serialises concurrent migrations ("apmap" in ASCII).
constexpr long long kMigrationLockKey = 0x61706d6170;
// Rows per multi-row INSERT: 13 parameters a measurement row stays far below libpq's 65535.
constexpr std::size_t kRowsPerStatement = 1000;
// A transaction that lost a deadlock or serialisation race is retried this often.
constexpr int kAttempts = 4;

// Positional parameters in text form; std::nullopt is SQL NULL. Doubles are written in the
// shortest form that reads back to the same bits (std::to_chars), so nothing is rounded.
class Params {
 public:
  Params& Text(std::string_view s) {
    values_.emplace_back(std::string(s));
    return *this;
  }
  Params& Int(std::int64_t v) {
    values_.emplace_back(std::to_string(v));
    return *this;
  }
  Params& Real(double v) {  // non-finite is NULL, as in SqliteStore
    if (!std::isfinite(v)) return Null();
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    values_.emplace_back(std::string(buffer, end));
    return *this;
  }
  Params& Floor(bool has_floor, int floor) {
    return has_floor ? Int(static_cast<std::int64_t>(floor)) : Null();
  }
  Params& Null() {
    values_.emplace_back(std::nullopt);
    return *this;
  }
  std::size_t size() const { return values_.size(); }
  std::vector<const char*> Pointers() const {
    std::vector<const char*> out;
    out.reserve(values_.size());
    for (const auto& v : values_) out.push_back(v ? v->c_str() : nullptr);
    return out;
  }

 private:
  std::vector<std::optional<std::string>> values_;
};

pqxx::result Exec(pqxx::work& tx, const std::string& sql, const Params& params) {
  const std::vector<const char*> pointers = params.Pointers();
  return tx.exec_params(sql, pqxx::prepare::make_dynamic_params(pointers));
}

// "$n" appended to out (std::string::append, not operator+: GCC 12's -Wrestrict false
// positive on "$" + std::to_string at -O3).
void AppendParam(std::string& out, std::size_t n) {
  out.push_back('$');
  out.append(std::to_string(n));
}

// "($1, $2, …), ($k, …)" for rows × columns parameters numbered from first.
std::string ValuesList(std::size_t rows, std::size_t columns, std::size_t first = 1) {
  std::string out;
  std::size_t n = first;
  for (std::size_t r = 0; r < rows; ++r) {
    out.append(r == 0 ? "(" : ", (");
    for (std::size_t c = 0; c < columns; ++c) {
      if (c > 0) out.append(", ");
      AppendParam(out, n++);
    }
    out.push_back(')');
  }
  return out;
}

double Real(const pqxx::field& f) {
  return f.is_null() ? std::numeric_limits<double>::quiet_NaN() : f.as<double>();
}
std::int64_t Int(const pqxx::field& f) { return f.as<std::int64_t>(); }
std::string Text(const pqxx::field& f) { return f.is_null() ? std::string() : f.as<std::string>(); }

// Marks bssids of the site dirty: a new job, or generation + 1 on an existing one. The lease
// stays (see the header); rows are locked in sorted order (std::set), like every other writer
// of jobs, so two writers never deadlock on them.
void MarkDirty(pqxx::work& tx, std::string_view site_id, const std::set<std::string>& bssids) {
  std::vector<std::string> list(bssids.begin(), bssids.end());
  for (std::size_t at = 0; at < list.size(); at += kRowsPerStatement) {
    const std::size_t n = std::min(kRowsPerStatement, list.size() - at);
    Params p;
    p.Text(site_id);
    std::string values;
    for (std::size_t i = 0; i < n; ++i) {
      values.append(i == 0 ? "($1, " : ", ($1, ");
      AppendParam(values, i + 2);
      values.append(", 1)");
      p.Text(list[at + i]);
    }
    Exec(tx,
         "INSERT INTO jobs (site_id, bssid, generation) VALUES " + values +
             " ON CONFLICT (site_id, bssid) DO UPDATE SET generation = jobs.generation + 1",
         p);
  }
}

std::unique_ptr<pqxx::connection> Connect(const std::string& conninfo) {
  auto c = std::make_unique<pqxx::connection>(conninfo);
  pqxx::nontransaction tx(*c);
  // Durability of an acknowledged batch must not depend on the server's configuration.
  tx.exec("SET synchronous_commit = on");
  tx.exec("SET default_transaction_isolation = 'read committed'");
  return c;
}

int AppliedVersion(pqxx::work& tx) {
  const pqxx::result r = tx.exec("SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
  return static_cast<int>(Int(r[0][0]));
}

void Migrate(pqxx::connection& c) {
  pqxx::work tx(c);
  tx.exec("SELECT pg_advisory_xact_lock(" + std::to_string(kMigrationLockKey) + ")");
  tx.exec(
      "CREATE TABLE IF NOT EXISTS schema_migrations ("
      "version INTEGER PRIMARY KEY CHECK (version >= 1), "
      "applied_s DOUBLE PRECISION NOT NULL)");
  const int have = AppliedVersion(tx);
  const auto migrations = Migrations();
  const int known = static_cast<int>(migrations.size());
  if (have > known) {
    throw StoreError("postgres: schema version " + std::to_string(have) +
                     " is newer than this apmap knows (" + std::to_string(known) + ")");
  }
  for (int k = have; k < known; ++k) {
    tx.exec(MigrationSql(migrations[static_cast<std::size_t>(k)], SqlDialect::kPostgres));
    tx.exec("INSERT INTO schema_migrations (version, applied_s) VALUES (" + std::to_string(k + 1) +
            ", extract(epoch FROM now()))");
  }
  tx.commit();
}

// libpqxx errors become StoreError, with the SQL state for SQL errors.
template <typename F>
auto Guard(F&& f) {
  try {
    return f();
  } catch (const pqxx::sql_error& e) {
    throw StoreError("postgres: " + std::string(e.what()) + " (SQLSTATE " + e.sqlstate() + ")");
  } catch (const pqxx::failure& e) {
    throw StoreError("postgres: " + std::string(e.what()));
  } catch (const pqxx::usage_error& e) {
    throw StoreError("postgres: " + std::string(e.what()));
  } catch (const pqxx::conversion_error& e) {
    throw StoreError("postgres: " + std::string(e.what()));
  }
}

class PostgresStore final : public Store {
 public:
  PostgresStore(std::string conninfo, const PostgresStoreOptions& options)
      : conninfo_(std::move(conninfo)) {
    if (options.connections < 1) throw StoreError("PostgresStoreOptions: connections >= 1");
    Guard([&] {
      auto first = Connect(conninfo_);
      Migrate(*first);
      connections_.push_back(std::move(first));
      for (int i = 1; i < options.connections; ++i) connections_.push_back(Connect(conninfo_));
    });
    for (auto& c : connections_) free_.push_back(c.get());
  }

  bool CreateSite(const Site& site) override {
    return Transact([&](pqxx::work& tx) {
      Params p;
      p.Text(site.id)
          .Real(site.origin_lat_deg)
          .Real(site.origin_lon_deg)
          .Real(site.origin_height_m)
          .Real(site.rotation_deg)
          .Real(site.extent_m);
      return !Exec(tx,
                   "INSERT INTO sites (id, origin_lat_deg, origin_lon_deg, origin_height_m, "
                   "rotation_deg, extent_m) VALUES ($1, $2, $3, $4, $5, $6) "
                   "ON CONFLICT (id) DO NOTHING RETURNING id",
                   p)
                  .empty();
    });
  }

  std::optional<Site> FindSite(std::string_view id) override {
    return Transact([&](pqxx::work& tx) -> std::optional<Site> {
      const pqxx::result r = Exec(tx,
                                  "SELECT id, origin_lat_deg, origin_lon_deg, origin_height_m, "
                                  "rotation_deg, extent_m FROM sites WHERE id = $1",
                                  Params().Text(id));
      if (r.empty()) return std::nullopt;
      return SiteOf(r[0]);
    });
  }

  std::vector<Site> Sites() override {
    return Transact([&](pqxx::work& tx) {
      std::vector<Site> out;
      for (const pqxx::row& row :
           tx.exec("SELECT id, origin_lat_deg, origin_lon_deg, origin_height_m, rotation_deg, "
                   "extent_m FROM sites ORDER BY id")) {
        out.push_back(SiteOf(row));
      }
      return out;
    });
  }

  KeyInfo AddKey(std::string_view key_sha256_hex, std::string_view name, Role role,
                 double now_s) override {
    return Transact([&](pqxx::work& tx) {
      KeyInfo info;
      info.name = name;
      info.role = role;
      info.created_s = now_s;
      info.contributor_id =
          Int(Exec(tx, "INSERT INTO contributors (name, created_s) VALUES ($1, $2) RETURNING id",
                   Params().Text(name).Real(now_s))[0][0]);
      Params p;
      p.Text(key_sha256_hex).Int(info.contributor_id).Text(name).Text(RoleName(role)).Real(now_s);
      info.key_id = Int(Exec(tx,
                             "INSERT INTO api_keys (key_sha256, contributor_id, name, role, "
                             "created_s) VALUES ($1, $2, $3, $4, $5) RETURNING id",
                             p)[0][0]);
      return info;
    });
  }

  std::optional<KeyInfo> FindKey(std::string_view key_sha256_hex) override {
    return Transact([&](pqxx::work& tx) -> std::optional<KeyInfo> {
      const pqxx::result r = Exec(tx, std::string(kKeyColumns) + " WHERE key_sha256 = $1",
                                  Params().Text(key_sha256_hex));
      if (r.empty()) return std::nullopt;
      return KeyOf(r[0]);
    });
  }

  std::vector<KeyInfo> Keys() override {
    return Transact([&](pqxx::work& tx) {
      std::vector<KeyInfo> out;
      for (const pqxx::row& row : tx.exec(std::string(kKeyColumns) + " ORDER BY id")) {
        out.push_back(KeyOf(row));
      }
      return out;
    });
  }

  std::optional<KeyInfo> RevokeKey(std::int64_t key_id, double now_s) override {
    return Transact([&](pqxx::work& tx) -> std::optional<KeyInfo> {
      Exec(tx, "UPDATE api_keys SET revoked_s = $2 WHERE id = $1 AND revoked_s IS NULL",
           Params().Int(key_id).Real(now_s));
      const pqxx::result r =
          Exec(tx, std::string(kKeyColumns) + " WHERE id = $1", Params().Int(key_id));
      if (r.empty()) return std::nullopt;
      return KeyOf(r[0]);
    });
  }

  bool ContributorExists(std::int64_t contributor_id) override {
    return Transact([&](pqxx::work& tx) {
      return !Exec(tx, "SELECT 1 FROM contributors WHERE id = $1", Params().Int(contributor_id))
                  .empty();
    });
  }

  BatchOutcome AddBatch(const NewBatch& b) override {
    return Transact([&](pqxx::work& tx) {
      BatchOutcome out;
      Params p;
      p.Text(b.site_id).Int(b.contributor_id);
      if (b.idempotency_key.empty()) {
        p.Null();
      } else {
        p.Text(b.idempotency_key);
      }
      p.Text(b.body_sha256)
          .Int(static_cast<std::int64_t>(b.accepted.size()))
          .Int(static_cast<std::int64_t>(b.rejected))
          .Text(b.errors_json)
          .Real(b.now_s);
      // On a key seen before, ON CONFLICT waits for the transaction that inserted it and then
      // inserts nothing; the SELECT (a new snapshot under READ COMMITTED) sees its batch.
      const pqxx::result inserted =
          Exec(tx,
               "INSERT INTO batches (site_id, contributor_id, idempotency_key, body_sha256, "
               "accepted, rejected, errors_json, created_s) "
               "VALUES ($1, $2, $3, $4, $5, $6, $7, $8) "
               "ON CONFLICT (contributor_id, idempotency_key) DO NOTHING RETURNING id",
               p);
      if (inserted.empty()) {
        const pqxx::result r = Exec(tx,
                                    "SELECT id, body_sha256, accepted, rejected, errors_json "
                                    "FROM batches WHERE contributor_id = $1 AND "
                                    "idempotency_key = $2",
                                    Params().Int(b.contributor_id).Text(b.idempotency_key));
        if (r.empty()) throw StoreError("postgres: idempotency key conflict without a batch");
        out.batch_id = Int(r[0][0]);
        out.idempotency_conflict = Text(r[0][1]) != b.body_sha256;
        out.accepted = static_cast<std::size_t>(Int(r[0][2]));
        out.rejected = static_cast<std::size_t>(Int(r[0][3]));
        out.errors_json = Text(r[0][4]);
        out.replayed = true;
        return out;  // nothing was written
      }
      out.batch_id = Int(inserted[0][0]);
      std::set<std::string> bssids;
      for (std::size_t at = 0; at < b.accepted.size(); at += kRowsPerStatement) {
        const std::size_t n = std::min(kRowsPerStatement, b.accepted.size() - at);
        Params rows;
        for (std::size_t i = at; i < at + n; ++i) {
          const Measurement& m = b.accepted[i];
          rows.Int(out.batch_id)
              .Text(b.site_id)
              .Int(b.contributor_id)
              .Real(m.t_s)
              .Text(m.bssid)
              .Text(m.ssid)
              .Real(m.freq_mhz)
              .Real(m.rssi_dbm)
              .Real(m.x_m)
              .Real(m.y_m)
              .Real(m.e_m)
              .Floor(m.has_floor, m.floor)
              .Text(m.device);
          bssids.insert(m.bssid);
        }
        Exec(tx,
             "INSERT INTO measurements (batch_id, site_id, contributor_id, t_s, bssid, ssid, "
             "freq_mhz, rssi_dbm, x_m, y_m, e_m, floor, device) VALUES " +
                 ValuesList(n, 13),
             rows);
      }
      MarkDirty(tx, b.site_id, bssids);
      out.accepted = b.accepted.size();
      out.rejected = b.rejected;
      out.errors_json = b.errors_json;
      return out;
    });
  }

  std::optional<BatchInfo> FindBatch(std::string_view site_id, std::int64_t batch_id) override {
    return Transact([&](pqxx::work& tx) -> std::optional<BatchInfo> {
      const pqxx::result r =
          Exec(tx,
               "SELECT b.id, b.contributor_id, b.site_id, "
               "(SELECT COUNT(*) FROM measurements m WHERE m.batch_id = b.id), "
               "(SELECT COUNT(*) FROM jobs j WHERE j.site_id = b.site_id AND j.bssid IN "
               "  (SELECT DISTINCT m.bssid FROM measurements m WHERE m.batch_id = b.id)) "
               "FROM batches b WHERE b.id = $1 AND b.site_id = $2",
               Params().Int(batch_id).Text(site_id));
      if (r.empty()) return std::nullopt;
      BatchInfo info;
      info.batch_id = Int(r[0][0]);
      info.contributor_id = Int(r[0][1]);
      info.site_id = Text(r[0][2]);
      info.measurements = static_cast<std::size_t>(Int(r[0][3]));
      info.processed = Int(r[0][4]) == 0;
      return info;
    });
  }

  SiteRows SiteMeasurementRows(std::string_view site_id) override {
    return Transact([&](pqxx::work& tx) {
      const pqxx::result r =
          Exec(tx,
               "SELECT m.t_s, m.bssid, m.ssid, m.freq_mhz, m.rssi_dbm, m.x_m, m.y_m, m.e_m, "
               "m.floor, m.device, m.contributor_id, m.batch_id, b.created_s "
               "FROM measurements m JOIN batches b ON b.id = m.batch_id "
               "WHERE m.site_id = $1 ORDER BY m.id",
               Params().Text(site_id));
      SiteRows out;
      out.measurements.reserve(r.size());
      for (const pqxx::row& row : r) {
        Measurement& m = out.measurements.emplace_back();
        m.t_s = Real(row[0]);
        m.bssid = Text(row[1]);
        m.ssid = Text(row[2]);
        m.freq_mhz = Real(row[3]);
        m.rssi_dbm = Real(row[4]);
        m.x_m = Real(row[5]);
        m.y_m = Real(row[6]);
        m.e_m = Real(row[7]);
        m.has_floor = !row[8].is_null();
        m.floor = m.has_floor ? static_cast<int>(Int(row[8])) : 0;
        m.device = Text(row[9]);
        out.contributor_ids.push_back(Int(row[10]));
        out.batch_ids.push_back(Int(row[11]));
        out.received_s.push_back(Real(row[12]));
      }
      return out;
    });
  }

  SiteStatus Status(std::string_view site_id) override {
    return Transact([&](pqxx::work& tx) {
      const pqxx::result r = Exec(tx,
                                  "SELECT (SELECT COUNT(*) FROM measurements WHERE site_id = $1), "
                                  "(SELECT COUNT(*) FROM aps WHERE site_id = $1), "
                                  "(SELECT COUNT(*) FROM jobs WHERE site_id = $1), "
                                  "(SELECT COUNT(*) FROM batches WHERE site_id = $1)",
                                  Params().Text(site_id));
      SiteStatus st;
      st.measurements = static_cast<std::size_t>(Int(r[0][0]));
      st.aps = static_cast<std::size_t>(Int(r[0][1]));
      st.pending_jobs = static_cast<std::size_t>(Int(r[0][2]));
      st.batches = static_cast<std::size_t>(Int(r[0][3]));
      return st;
    });
  }

  EraseOutcome EraseContributor(std::int64_t contributor_id, double /*now_s*/) override {
    return Transact([&](pqxx::work& tx) {
      std::map<std::string, std::set<std::string>> touched;  // site -> BSSIDs
      for (const pqxx::row& row : Exec(tx,
                                       "SELECT DISTINCT site_id, bssid FROM measurements "
                                       "WHERE contributor_id = $1",
                                       Params().Int(contributor_id))) {
        touched[Text(row[0])].insert(Text(row[1]));
      }
      for (const auto& [site, bssids] : touched) MarkDirty(tx, site, bssids);
      EraseOutcome out;
      out.measurements = Exec(tx, "DELETE FROM measurements WHERE contributor_id = $1",
                              Params().Int(contributor_id))
                             .affected_rows();
      out.batches =
          Exec(tx, "DELETE FROM batches WHERE contributor_id = $1", Params().Int(contributor_id))
              .affected_rows();
      return out;
    });
  }

  std::vector<std::string> SitesWithPendingJobs() override {
    return Transact([&](pqxx::work& tx) {
      std::vector<std::string> out;
      for (const pqxx::row& row : tx.exec("SELECT DISTINCT site_id FROM jobs ORDER BY site_id")) {
        out.push_back(Text(row[0]));
      }
      return out;
    });
  }

  void ReleaseLeases(std::string_view owner) override {
    Transact([&](pqxx::work& tx) {
      Exec(tx, "UPDATE jobs SET lease_owner = NULL, lease_until_s = NULL WHERE lease_owner = $1",
           Params().Text(owner));
      return 0;
    });
  }

  std::vector<ClaimedJob> ClaimJobs(std::string_view site_id, std::string_view owner, double now_s,
                                    double lease_s) override {
    return Transact([&](pqxx::work& tx) {
      std::vector<ClaimedJob> out;
      // Another worker claiming this site right now: skip it rather than wait.
      if (Exec(tx, "SELECT id FROM sites WHERE id = $1 FOR NO KEY UPDATE SKIP LOCKED",
               Params().Text(site_id))
              .empty()) {
        return out;
      }
      // Another worker re-estimating this site: one at a time (see the header).
      if (!Exec(tx,
                "SELECT 1 FROM jobs WHERE site_id = $1 AND lease_owner IS NOT NULL AND "
                "lease_owner <> $2 AND lease_until_s >= $3 LIMIT 1",
                Params().Text(site_id).Text(owner).Real(now_s))
               .empty()) {
        return out;
      }
      const pqxx::result r =
          Exec(tx,
               "UPDATE jobs j SET lease_owner = $2, lease_until_s = $4 FROM "
               "(SELECT bssid FROM jobs WHERE site_id = $1 AND (lease_owner IS NULL OR "
               "lease_owner = $2 OR lease_until_s IS NULL OR lease_until_s < $3) "
               "FOR UPDATE SKIP LOCKED) c "
               "WHERE j.site_id = $1 AND j.bssid = c.bssid RETURNING j.bssid, j.generation",
               Params().Text(site_id).Text(owner).Real(now_s).Real(now_s + lease_s));
      for (const pqxx::row& row : r) out.push_back({Text(row[0]), Int(row[1])});
      std::sort(out.begin(), out.end(),
                [](const ClaimedJob& a, const ClaimedJob& b) { return a.bssid < b.bssid; });
      return out;
    });
  }

  void PublishMap(std::string_view site_id, const std::vector<formats::ApRecord>& aps,
                  std::string_view owner, const std::vector<ClaimedJob>& jobs,
                  const std::vector<locate::ApBlock>& blocks) override {
    Transact([&](pqxx::work& tx) {
      // The owner's leases, locked: no claim can take them until this commits.
      std::map<std::string, std::int64_t, std::less<>> held;
      for (const pqxx::row& row : Exec(tx,
                                       "SELECT bssid, generation FROM jobs WHERE site_id = $1 "
                                       "AND lease_owner = $2 ORDER BY bssid FOR UPDATE",
                                       Params().Text(site_id).Text(owner))) {
        held.emplace(Text(row[0]), Int(row[1]));
      }
      for (const ClaimedJob& j : jobs) {
        if (held.find(j.bssid) == held.end()) return 0;  // the lease was lost: a stale map
      }
      Exec(tx, "DELETE FROM aps WHERE site_id = $1", Params().Text(site_id));
      for (std::size_t at = 0; at < aps.size(); at += kRowsPerStatement) {
        const std::size_t n = std::min(kRowsPerStatement, aps.size() - at);
        Params p;
        for (std::size_t i = at; i < at + n; ++i) {
          const formats::ApRecord& a = aps[i];
          p.Text(site_id)
              .Text(a.bssid)
              .Text(a.ssid)
              .Floor(a.has_floor, a.floor)
              .Real(a.x_m)
              .Real(a.y_m)
              .Text(a.method)
              .Real(a.a_m2)
              .Real(a.area95_m2)
              .Real(a.r95_m)
              .Int(static_cast<std::int64_t>(a.n_meas))
              .Text(a.flags)
              .Real(a.c_dbm)
              .Real(a.n)
              .Text(a.note);
        }
        Exec(tx,
             "INSERT INTO aps (site_id, bssid, ssid, floor, x_m, y_m, method, a_m2, area95_m2, "
             "r95_m, n_meas, flags, c_dbm, n, note) VALUES " +
                 ValuesList(n, 15),
             p);
      }
      for (std::size_t at = 0; at < blocks.size(); at += kRowsPerStatement) {
        const std::size_t n = std::min(kRowsPerStatement, blocks.size() - at);
        Params p;
        for (std::size_t i = at; i < at + n; ++i) {
          const locate::ApBlock& b = blocks[i];
          p.Text(site_id)
              .Text(b.bssid)
              .Int(b.block_count)
              .Real(b.block_first_s)
              .Real(b.block_last_s)
              .Int(b.forget_through_batch);
        }
        Exec(tx,
             "INSERT INTO ap_blocks (site_id, bssid, block_count, block_first_s, block_last_s, "
             "forget_through_batch) VALUES " +
                 ValuesList(n, 6) +
                 " ON CONFLICT (site_id, bssid) DO UPDATE SET block_count = "
                 "excluded.block_count, block_first_s = excluded.block_first_s, block_last_s = "
                 "excluded.block_last_s, forget_through_batch = excluded.forget_through_batch",
             p);
      }
      for (std::size_t at = 0; at < jobs.size(); at += kRowsPerStatement) {
        const std::size_t n = std::min(kRowsPerStatement, jobs.size() - at);
        Params p;
        p.Text(site_id).Text(owner);
        std::string values;
        for (std::size_t i = 0; i < n; ++i) {
          values.append(i == 0 ? "(" : ", (");
          AppendParam(values, 2 * i + 3);
          values.append(", ");
          AppendParam(values, 2 * i + 4);
          values.append("::bigint)");
          p.Text(jobs[at + i].bssid).Int(jobs[at + i].generation);
        }
        Exec(tx,
             "DELETE FROM jobs j USING (VALUES " + values +
                 ") AS c(bssid, generation) WHERE j.site_id = $1 AND j.lease_owner = $2 AND "
                 "j.bssid = c.bssid AND j.generation = c.generation",
             p);
      }
      // Jobs re-dirtied since the claim stay pending, free for the next round.
      Exec(tx,
           "UPDATE jobs SET lease_owner = NULL, lease_until_s = NULL "
           "WHERE site_id = $1 AND lease_owner = $2",
           Params().Text(site_id).Text(owner));
      return 0;
    });
  }

  std::vector<locate::ApBlock> ApBlocks(std::string_view site_id) override {
    return Transact([&](pqxx::work& tx) {
      std::vector<locate::ApBlock> out;
      for (const pqxx::row& row :
           Exec(tx,
                "SELECT bssid, block_count, block_first_s, block_last_s, forget_through_batch "
                "FROM ap_blocks WHERE site_id = $1 ORDER BY bssid",
                Params().Text(site_id))) {
        locate::ApBlock& b = out.emplace_back();
        b.bssid = Text(row[0]);
        b.block_count = static_cast<int>(Int(row[1]));
        b.block_first_s = Real(row[2]);
        b.block_last_s = Real(row[3]);
        b.forget_through_batch = Int(row[4]);
      }
      return out;
    });
  }

  std::vector<formats::ApRecord> Map(std::string_view site_id) override {
    return Transact([&](pqxx::work& tx) {
      const pqxx::result r =
          Exec(tx,
               "SELECT bssid, ssid, floor, x_m, y_m, method, a_m2, area95_m2, r95_m, n_meas, "
               "flags, c_dbm, n, note FROM aps WHERE site_id = $1 ORDER BY bssid",
               Params().Text(site_id));
      std::vector<formats::ApRecord> out;
      out.reserve(r.size());
      for (const pqxx::row& row : r) {
        formats::ApRecord& a = out.emplace_back();
        a.bssid = Text(row[0]);
        a.ssid = Text(row[1]);
        a.has_floor = !row[2].is_null();
        a.floor = a.has_floor ? static_cast<int>(Int(row[2])) : 0;
        a.x_m = Real(row[3]);
        a.y_m = Real(row[4]);
        a.method = Text(row[5]);
        a.a_m2 = Real(row[6]);
        a.area95_m2 = Real(row[7]);
        a.r95_m = Real(row[8]);
        a.n_meas = static_cast<std::size_t>(Int(row[9]));
        a.flags = Text(row[10]);
        a.c_dbm = Real(row[11]);
        a.n = Real(row[12]);
        a.note = Text(row[13]);
      }
      return out;
    });
  }

 private:
  static constexpr std::string_view kKeyColumns =
      "SELECT id, contributor_id, name, role, created_s, revoked_s FROM api_keys";
  static KeyInfo KeyOf(const pqxx::row& row) {
    KeyInfo k;
    k.key_id = Int(row[0]);
    k.contributor_id = Int(row[1]);
    k.name = Text(row[2]);
    const std::optional<Role> role = RoleFromName(Text(row[3]));
    if (!role) throw StoreError("postgres: unknown role in api_keys");
    k.role = *role;
    k.created_s = Real(row[4]);
    k.revoked_s = Real(row[5]);
    return k;
  }

  static Site SiteOf(const pqxx::row& row) {
    Site site;
    site.id = Text(row[0]);
    site.origin_lat_deg = Real(row[1]);
    site.origin_lon_deg = Real(row[2]);
    site.origin_height_m = Real(row[3]);
    site.rotation_deg = Real(row[4]);
    site.extent_m = Real(row[5]);
    return site;
  }

  // Runs f in one READ COMMITTED transaction on a pooled session and commits. A transaction
  // that lost a deadlock or serialisation race is retried (it left nothing behind); a broken
  // session (also one the server ended) is reconnected once. A commit whose outcome is unknown
  // (in_doubt_error) is an error: the client retries with its idempotency key.
  template <typename F>
  std::invoke_result_t<F&, pqxx::work&> Transact(F&& f) {
    Session session(*this);
    return Guard([&] {
      for (int attempt = 1;; ++attempt) {
        try {
          pqxx::work tx(session.connection());
          auto result = f(tx);
          tx.commit();
          return result;
        } catch (const pqxx::transaction_rollback&) {
          if (attempt >= kAttempts) throw;
        } catch (const pqxx::broken_connection&) {
          if (attempt >= 2) throw;
          session.Reconnect();
        } catch (const pqxx::sql_error&) {
          // A session the server ended (restart, pg_terminate_backend: SQLSTATE 57P01) reports
          // that as an SQL error first; the transaction did not commit, so reconnect and retry.
          if (attempt >= 2 || session.connection().is_open()) throw;
          session.Reconnect();
        }
      }
    });
  }

  // A pooled connection checked out for one call.
  class Session {
   public:
    explicit Session(PostgresStore& store) : store_(store) {
      std::unique_lock lock(store_.pool_mutex_);
      store_.pool_cv_.wait(lock, [&] { return !store_.free_.empty(); });
      connection_ = store_.free_.back();
      store_.free_.pop_back();
    }
    ~Session() {
      {
        std::lock_guard lock(store_.pool_mutex_);
        store_.free_.push_back(connection_);
      }
      store_.pool_cv_.notify_one();
    }
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    pqxx::connection& connection() { return *connection_; }
    // Replaces this session's broken connection (connections_ is shared: swap under the lock).
    void Reconnect() {
      std::unique_ptr<pqxx::connection> fresh = Connect(store_.conninfo_);
      std::lock_guard lock(store_.pool_mutex_);
      for (auto& c : store_.connections_) {
        if (c.get() != connection_) continue;
        c = std::move(fresh);
        connection_ = c.get();
        break;
      }
    }

   private:
    PostgresStore& store_;
    pqxx::connection* connection_ = nullptr;
  };

  std::string conninfo_;
  std::vector<std::unique_ptr<pqxx::connection>> connections_;  // owned; guarded by pool_mutex_
  std::mutex pool_mutex_;
  std::condition_variable pool_cv_;
  std::vector<pqxx::connection*> free_;
};

}  // namespace

bool PostgresAvailable() { return true; }

std::unique_ptr<Store> OpenPostgresStore(const std::string& conninfo,
                                         const PostgresStoreOptions& options) {
  return std::make_unique<PostgresStore>(conninfo, options);
}

int PostgresSchemaVersion(const std::string& conninfo) {
  try {
    pqxx::connection c(conninfo);
    pqxx::work tx(c);
    if (tx.exec("SELECT to_regclass('schema_migrations')")[0][0].is_null()) return 0;
    return AppliedVersion(tx);
  } catch (const pqxx::failure& e) {
    throw StoreError("postgres: " + std::string(e.what()));
  }
}

}  // namespace apmap::storage

#else  // built without libpqxx

namespace apmap::storage {

bool PostgresAvailable() { return false; }

std::unique_ptr<Store> OpenPostgresStore(const std::string& /*conninfo*/,
                                         const PostgresStoreOptions& /*options*/) {
  throw StoreError("this apmap was built without PostgreSQL support (libpqxx-dev not found)");
}

int PostgresSchemaVersion(const std::string& /*conninfo*/) {
  throw StoreError("this apmap was built without PostgreSQL support (libpqxx-dev not found)");
}

}  // namespace apmap::storage

#endif
