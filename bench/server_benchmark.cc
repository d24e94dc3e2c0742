// The crowdsourcing server (issue 11): ingest through HTTP against raw SQLite inserts of the
// same rows in the same run, and geolocate latency (p99) with 4 concurrent clients.
//   build/bench/server_benchmark --benchmark_min_time=2
// Results and machine: docs/performance.md. Loopback only; the server runs in-process on a
// free port with a temp database (removed at exit).
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "apmap/formats/measurement_file.h"
#include "apmap/locate/survey_simulator.h"
#include "apmap/server/server.h"
#include "apmap/storage/key_hash.h"
#include "apmap/storage/migrations.h"
#include "apmap/storage/sqlite_store.h"

// Last: <httplib.h> pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace {

using nlohmann::json;
using namespace apmap;

// The simulated office survey (thesis §10.2) as one batch of rows.
const std::vector<Measurement>& Rows() {
  static const std::vector<Measurement> rows = locate::SimulateSurvey({}).measurements;
  return rows;
}

const std::string& RowsCsv() {
  static const std::string csv = [] {
    std::ostringstream out;
    formats::WriteMeasurements(out, Rows());
    return out.str();
  }();
  return csv;
}

struct Fixture {
  std::filesystem::path dir;
  std::unique_ptr<storage::Store> store;
  std::unique_ptr<server::Server> srv;
  std::thread thread;
  int port = 0;
  std::string contributor, reader;

  explicit Fixture(bool run_worker) {
    dir = std::filesystem::temp_directory_path() /
          ("apmap_server_bench_" + std::to_string(getpid()) + (run_worker ? "_w" : ""));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    store = storage::OpenSqliteStore(dir / "apmap.db");
    contributor = storage::NewApiKey();
    reader = storage::NewApiKey();
    store->AddKey(storage::Sha256Hex(contributor), "phone", storage::Role::kContributor, 0);
    store->AddKey(storage::Sha256Hex(reader), "viewer", storage::Role::kReader, 0);
    store->CreateSite({.id = "office", .origin_lat_deg = 55.7105, .origin_lon_deg = 13.21});
    server::ServerOptions o;
    o.port = 0;
    o.threads = 8;
    o.rate_limit = {.rate_per_s = 1e9, .burst = 1e9};
    o.worker.poll_s = 0.05;
    o.run_worker = run_worker;
    srv = std::make_unique<server::Server>(*store, o);
    port = srv->Bind();
    thread = std::thread([this] { srv->Run(); });
  }
  ~Fixture() {
    srv->Stop();
    thread.join();
    srv.reset();
    store.reset();
    std::filesystem::remove_all(dir);
  }
  void WaitForMap() {
    while (store->Status("office").pending_jobs > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
};

// Ingest is measured without the re-estimation worker (it would re-estimate the growing site
// after every batch on the same two cores, which measures `locate`, not ingest); geolocate
// with it (the map has to exist).
Fixture& F(bool run_worker) {
  if (run_worker) {
    static Fixture with_worker(true);
    return with_worker;
  }
  static Fixture ingest_only(false);
  return ingest_only;
}

// One batch of the survey's rows per iteration through POST /measurements (CSV, parse,
// validate, one transaction with fsync).
void BM_IngestHttp(benchmark::State& state) {
  Fixture& f = F(false);
  httplib::Client c("127.0.0.1", f.port);
  const httplib::Headers h = {{"Authorization", "Bearer " + f.contributor}};
  for (auto _ : state) {
    auto r = c.Post("/v1/sites/office/measurements", h, RowsCsv(), "text/csv");
    if (!r || r->status != 202) state.SkipWithError("ingest failed");
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(Rows().size()));
}
BENCHMARK(BM_IngestHttp)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same rows with sqlite3 alone: one prepared INSERT per row into the same table layout
// (WAL, synchronous=FULL), one transaction per batch — the floor the HTTP path is measured on.
void BM_IngestRawSqlite(benchmark::State& state) {
  const std::filesystem::path path = F(false).dir / "raw.db";
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;", nullptr, nullptr, nullptr);
  sqlite3_exec(db,
               "CREATE TABLE IF NOT EXISTS measurements (id INTEGER PRIMARY KEY, batch_id BIGINT, "
               "site_id TEXT, contributor_id BIGINT, t_s DOUBLE PRECISION, bssid TEXT, ssid TEXT, "
               "freq_mhz DOUBLE PRECISION, rssi_dbm DOUBLE PRECISION, x_m DOUBLE PRECISION, "
               "y_m DOUBLE PRECISION, e_m DOUBLE PRECISION, floor BIGINT, device TEXT)",
               nullptr, nullptr, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO measurements (batch_id, site_id, contributor_id, t_s, bssid, "
                     "ssid, freq_mhz, rssi_dbm, x_m, y_m, e_m, floor, device) VALUES "
                     "(?,?,?,?,?,?,?,?,?,?,?,?,?)",
                     -1, &s, nullptr);
  std::int64_t batch = 0;
  for (auto _ : state) {
    ++batch;
    sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    for (const Measurement& m : Rows()) {
      sqlite3_bind_int64(s, 1, batch);
      sqlite3_bind_text(s, 2, "office", -1, SQLITE_STATIC);
      sqlite3_bind_int64(s, 3, 1);
      sqlite3_bind_double(s, 4, m.t_s);
      sqlite3_bind_text(s, 5, m.bssid.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(s, 6, m.ssid.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_double(s, 7, m.freq_mhz);
      sqlite3_bind_double(s, 8, m.rssi_dbm);
      sqlite3_bind_double(s, 9, m.x_m);
      sqlite3_bind_double(s, 10, m.y_m);
      sqlite3_bind_double(s, 11, m.e_m);
      sqlite3_bind_null(s, 12);
      sqlite3_bind_text(s, 13, m.device.c_str(), -1, SQLITE_STATIC);
      sqlite3_step(s);
      sqlite3_reset(s);
    }
    sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(Rows().size()));
}
BENCHMARK(BM_IngestRawSqlite)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same rows into the store's own schema (migrations.h: foreign keys on, three indexes,
// CHECK constraints) with sqlite3 alone, one batch row and one transaction per batch: what
// the HTTP path costs beyond the database itself.
void BM_IngestRawSqliteStoreSchema(benchmark::State& state) {
  const std::filesystem::path path = F(false).dir / "raw_schema.db";
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;",
               nullptr, nullptr, nullptr);
  sqlite3_exec(
      db, storage::MigrationSql(storage::Migrations()[0], storage::SqlDialect::kSqlite).c_str(),
      nullptr, nullptr, nullptr);
  sqlite3_exec(db,
               "INSERT INTO sites (id, origin_lat_deg, origin_lon_deg) VALUES ('office', 0, 0);"
               "INSERT INTO contributors (id, name, created_s) VALUES (1, 'phone', 0);",
               nullptr, nullptr, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO measurements (batch_id, site_id, contributor_id, t_s, bssid, "
                     "ssid, freq_mhz, rssi_dbm, x_m, y_m, e_m, floor, device) VALUES "
                     "(?,?,?,?,?,?,?,?,?,?,?,?,?)",
                     -1, &s, nullptr);
  sqlite3_stmt* b = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO batches (site_id, contributor_id, body_sha256, accepted, "
                     "rejected, errors_json, created_s) VALUES ('office', 1, "
                     "'0000000000000000000000000000000000000000000000000000000000000000', 0, 0, "
                     "'[]', 0)",
                     -1, &b, nullptr);
  for (auto _ : state) {
    sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    sqlite3_step(b);
    sqlite3_reset(b);
    const std::int64_t batch = sqlite3_last_insert_rowid(db);
    for (const Measurement& m : Rows()) {
      sqlite3_bind_int64(s, 1, batch);
      sqlite3_bind_text(s, 2, "office", -1, SQLITE_STATIC);
      sqlite3_bind_int64(s, 3, 1);
      sqlite3_bind_double(s, 4, m.t_s);
      sqlite3_bind_text(s, 5, m.bssid.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(s, 6, m.ssid.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_double(s, 7, m.freq_mhz);
      sqlite3_bind_double(s, 8, m.rssi_dbm);
      sqlite3_bind_double(s, 9, m.x_m);
      sqlite3_bind_double(s, 10, m.y_m);
      sqlite3_bind_double(s, 11, m.e_m);
      sqlite3_bind_null(s, 12);
      sqlite3_bind_text(s, 13, m.device.c_str(), -1, SQLITE_STATIC);
      if (sqlite3_step(s) != SQLITE_DONE) state.SkipWithError(sqlite3_errmsg(db));
      sqlite3_reset(s);
    }
    sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  }
  sqlite3_finalize(s);
  sqlite3_finalize(b);
  sqlite3_close(db);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(Rows().size()));
}
BENCHMARK(BM_IngestRawSqliteStoreSchema)->Unit(benchmark::kMillisecond)->UseRealTime();

// POST /v1/geolocate with one of the survey's scans, 4 client threads at once; the counter
// p99_ms is the 99th percentile of the per-request latencies of all threads.
std::mutex g_latency_mutex;
std::vector<double> g_latencies_ms;

void BM_Geolocate4Clients(benchmark::State& state) {
  Fixture& f = F(true);
  static std::once_flag once;
  std::call_once(once, [&f] {
    httplib::Client c("127.0.0.1", f.port);
    c.Post("/v1/sites/office/measurements", {{"Authorization", "Bearer " + f.contributor}},
           RowsCsv(), "text/csv");
    f.WaitForMap();
  });
  // The first scan (rows with the first row's time and position) as the query.
  json wifi = json::array();
  for (const Measurement& m : Rows()) {
    if (m.t_s != Rows()[0].t_s || m.x_m != Rows()[0].x_m) break;
    wifi.push_back({{"macAddress", m.bssid}, {"signalStrength", m.rssi_dbm}});
  }
  const std::string body = json({{"wifiAccessPoints", wifi}}).dump();
  httplib::Client c("127.0.0.1", f.port);
  const std::string path = "/v1/geolocate?key=" + f.reader;
  std::vector<double> mine;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = c.Post(path.c_str(), body, "application/json");
    mine.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!r || (r->status != 200 && r->status != 404)) state.SkipWithError("geolocate failed");
  }
  {
    std::lock_guard lock(g_latency_mutex);
    g_latencies_ms.insert(g_latencies_ms.end(), mine.begin(), mine.end());
  }
  if (state.thread_index() == 0) {
    // Wait for the others' samples (they finish their loop at the same time).
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard lock(g_latency_mutex);
    std::vector<double> all = g_latencies_ms;
    std::sort(all.begin(), all.end());
    if (!all.empty()) {
      state.counters["p50_ms"] = all[all.size() / 2];
      state.counters["p99_ms"] = all[std::min(all.size() - 1, all.size() * 99 / 100)];
      state.counters["samples"] = static_cast<double>(all.size());
    }
    g_latencies_ms.clear();
  }
}
BENCHMARK(BM_Geolocate4Clients)->Threads(4)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
