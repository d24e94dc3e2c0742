// The PostgreSQL store against a throwaway cluster (run by tests/storage/with_pg_cluster.sh,
// which sets APMAP_TEST_PG_SOCKET_DIR; without it every test skips): the Store contract that
// both stores must keep (parameterised: SQLite and PostgreSQL), migrations and re-open,
// idempotency under two concurrent submissions of one key, SKIP LOCKED claiming by concurrent
// workers, lease expiry and reclaim, and the map of 1 worker against the map of 3 concurrent
// workers (and against `apmap locate` on the stored measurements), positions within 1 cm.
#include "apmap/storage/postgres_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <pqxx/pqxx>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/survey_simulator.h"
#include "apmap/server/map_worker.h"
#include "apmap/storage/key_hash.h"
#include "apmap/storage/migrations.h"
#include "apmap/storage/sqlite_store.h"

namespace apmap::storage {
namespace {

const char* SocketDir() { return std::getenv("APMAP_TEST_PG_SOCKET_DIR"); }

std::string Conninfo(const std::string& dbname) {
  return std::string("host=") + SocketDir() + " user=postgres dbname=" + dbname;
}

// A new, empty database in the test cluster; its conninfo.
std::string FreshDatabase() {
  static std::atomic<int> counter{0};
  const std::string name =
      "apmap_t" + std::to_string(getpid()) + "_" + std::to_string(counter.fetch_add(1));
  pqxx::connection c(Conninfo("postgres"));
  pqxx::nontransaction tx(c);
  tx.exec("CREATE DATABASE " + name);
  return Conninfo(name);
}

std::size_t Scalar(const std::string& conninfo, const std::string& sql) {
  pqxx::connection c(conninfo);
  pqxx::work tx(c);
  return tx.exec(sql)[0][0].as<std::size_t>();
}

Measurement Row(const std::string& bssid, double rssi_dbm, double x_m) {
  Measurement m;
  m.t_s = 1.0;
  m.bssid = bssid;
  m.rssi_dbm = rssi_dbm;
  m.x_m = x_m;
  m.y_m = 2.0;
  m.e_m = 1.0;
  m.floor = 3;
  m.has_floor = true;
  m.device = "phone";
  return m;
}

NewBatch Batch(std::int64_t contributor, std::vector<Measurement> rows, std::string key = {},
               std::string body = "body", std::string site = "office") {
  NewBatch b;
  b.site_id = std::move(site);
  b.contributor_id = contributor;
  b.idempotency_key = std::move(key);
  b.body_sha256 = Sha256Hex(body);
  b.accepted = std::move(rows);
  b.errors_json = "[]";
  b.now_s = 100.0;
  return b;
}

std::string SiteName(int i) {
  std::string name = "site";
  name.append(std::to_string(i));
  return name;
}

// --- the contract, for both stores -------------------------------------------------------------

class StoreContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgres") {
      if (SocketDir() == nullptr) {
        GTEST_SKIP() << "no test cluster: run through tests/storage/with_pg_cluster.sh";
      }
      conninfo_ = FreshDatabase();
    } else {
      dir_ = std::filesystem::temp_directory_path() /
             ("apmap_contract_" + std::to_string(getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name());
      std::filesystem::remove_all(dir_);
      std::filesystem::create_directories(dir_);
    }
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::unique_ptr<Store> Open() {
    if (GetParam() == "postgres") return OpenPostgresStore(conninfo_);
    return OpenSqliteStore(dir_ / "apmap.db");
  }
  int SchemaVersion() {
    if (GetParam() == "postgres") return PostgresSchemaVersion(conninfo_);
    return SqliteSchemaVersion(dir_ / "apmap.db");
  }
  std::string conninfo_;
  std::filesystem::path dir_;
};

TEST_P(StoreContract, FreshIsMigratedAndReopenKeepsData) {
  {
    auto store = Open();
    ASSERT_TRUE(
        store->CreateSite({.id = "office", .origin_lat_deg = 55.7, .origin_lon_deg = 13.2}));
    EXPECT_FALSE(store->CreateSite({.id = "office"}));
    const KeyInfo k = store->AddKey(Sha256Hex("k1"), "alice", Role::kContributor, 1.0);
    Measurement m = Row("00:11:22:33:44:55", -50, 0.1 + 0.2);
    m.t_s = 1.7e9 + 0.123456789;  // exact round trip of doubles through the store
    store->AddBatch(Batch(k.contributor_id, {m}));
  }
  EXPECT_EQ(SchemaVersion(), KnownSchemaVersion());
  auto store = Open();  // re-open: no migration runs twice
  EXPECT_EQ(SchemaVersion(), KnownSchemaVersion());
  if (GetParam() == "postgres") {
    EXPECT_EQ(Scalar(conninfo_, "SELECT COUNT(*) FROM schema_migrations"),
              static_cast<std::size_t>(KnownSchemaVersion()));
  }
  ASSERT_TRUE(store->FindSite("office"));
  EXPECT_DOUBLE_EQ(store->FindSite("office")->origin_lat_deg, 55.7);
  EXPECT_EQ(store->Sites().size(), 1u);
  const auto key = store->FindKey(Sha256Hex("k1"));
  ASSERT_TRUE(key);
  EXPECT_EQ(key->role, Role::kContributor);
  EXPECT_EQ(key->name, "alice");
  EXPECT_TRUE(store->ContributorExists(key->contributor_id));
  EXPECT_FALSE(store->ContributorExists(key->contributor_id + 1000));
  EXPECT_FALSE(store->FindKey(Sha256Hex("k2")));
  const std::vector<Measurement> rows = store->SiteMeasurements("office");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].bssid, "00:11:22:33:44:55");
  EXPECT_EQ(rows[0].x_m, 0.1 + 0.2);  // bit-exact
  EXPECT_EQ(rows[0].t_s, 1.7e9 + 0.123456789);
  EXPECT_TRUE(rows[0].has_floor);
  EXPECT_EQ(rows[0].floor, 3);
  EXPECT_EQ(rows[0].device, "phone");
}

TEST_P(StoreContract, CheckConstraintRollsBackTheWholeBatch) {
  auto store = Open();
  store->CreateSite({.id = "office"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  // The second row breaks CHECK (rssi_dbm < 0): nothing of the batch may remain.
  EXPECT_THROW(store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0),
                                                        Row("00:11:22:33:44:66", 5, 1.0)})),
               StoreError);
  const SiteStatus s = store->Status("office");
  EXPECT_EQ(s.measurements, 0u);
  EXPECT_EQ(s.batches, 0u);
  EXPECT_EQ(s.pending_jobs, 0u);
  // A site breaking its CHECK (latitude beyond 90°) is refused.
  EXPECT_THROW(store->CreateSite({.id = "pole", .origin_lat_deg = 91.0}), StoreError);
}

TEST_P(StoreContract, SameIdempotencyKeyStoresOnce) {
  auto store = Open();
  store->CreateSite({.id = "office"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  const BatchOutcome first =
      store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}, "abc"));
  const BatchOutcome again =
      store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}, "abc"));
  EXPECT_FALSE(first.replayed);
  EXPECT_TRUE(again.replayed);
  EXPECT_FALSE(again.idempotency_conflict);
  EXPECT_EQ(again.batch_id, first.batch_id);
  EXPECT_EQ(again.accepted, 1u);
  EXPECT_EQ(store->Status("office").measurements, 1u);
  const BatchOutcome other = store->AddBatch(
      Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}, "abc", "another body"));
  EXPECT_TRUE(other.idempotency_conflict);
  EXPECT_EQ(store->Status("office").measurements, 1u);
  // The key is per contributor: another contributor's "abc" is a new batch.
  const KeyInfo k2 = store->AddKey(Sha256Hex("k2"), "b", Role::kContributor, 1.0);
  EXPECT_FALSE(
      store->AddBatch(Batch(k2.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}, "abc"))
          .replayed);
  // No key: every call is a new batch.
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}));
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}));
  EXPECT_EQ(store->Status("office").batches, 4u);
  const auto info = store->FindBatch("office", first.batch_id);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->measurements, 1u);
  EXPECT_FALSE(info->processed);
  EXPECT_FALSE(store->FindBatch("elsewhere", first.batch_id));
}

TEST_P(StoreContract, JobsAreLeasedReclaimedAndCompleted) {
  auto store = Open();
  store->CreateSite({.id = "office"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  store->AddBatch(Batch(k.contributor_id,
                        {Row("00:11:22:33:44:55", -50, 1.0), Row("00:11:22:33:44:66", -60, 1.0)}));
  EXPECT_EQ(store->SitesWithPendingJobs(), std::vector<std::string>{"office"});
  const auto claimed = store->ClaimJobs("office", "w1", 1000.0, 60.0);
  ASSERT_EQ(claimed.size(), 2u);
  EXPECT_TRUE(store->ClaimJobs("office", "w2", 1030.0, 60.0).empty());  // leased
  // w1 "crashed": after the lease, w2 takes the jobs.
  const auto reclaimed = store->ClaimJobs("office", "w2", 1061.0, 60.0);
  ASSERT_EQ(reclaimed.size(), 2u);
  // A batch dirties one BSSID again while w2 works: that job must stay pending.
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:66", -61, 2.0)}));
  formats::ApRecord ap;
  ap.bssid = "00:11:22:33:44:55";
  ap.x_m = 1.0;
  ap.y_m = 2.0;
  ap.method = "field";
  ap.n_meas = 1;
  store->PublishMap("office", {ap}, "w1", reclaimed);  // w1 no longer owns them: no job done
  EXPECT_EQ(store->Status("office").pending_jobs, 2u);
  store->PublishMap("office", {ap}, "w2", reclaimed);
  EXPECT_EQ(store->Status("office").pending_jobs, 1u);
  ASSERT_EQ(store->Map("office").size(), 1u);
  EXPECT_DOUBLE_EQ(store->Map("office")[0].x_m, 1.0);
  EXPECT_FALSE(store->Map("office")[0].has_floor);
  EXPECT_TRUE(std::isnan(store->Map("office")[0].r95_m));
  store->ReleaseLeases("w2");
  const auto last = store->ClaimJobs("office", "w3", 1062.0, 60.0);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].bssid, "00:11:22:33:44:66");
  store->PublishMap("office", {ap}, "w3", last);
  EXPECT_EQ(store->Status("office").pending_jobs, 0u);
  EXPECT_TRUE(store->SitesWithPendingJobs().empty());
}

// The moved-AP block state (locate/moved_ap.h) is stored with the map: a publish upserts the
// blocks it carries by BSSID and leaves the others; migration 2 made the table.
TEST_P(StoreContract, ApBlocksAreStoredWithTheMap) {
  auto store = Open();
  store->CreateSite({.id = "office"});
  store->CreateSite({.id = "lab"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}));
  EXPECT_TRUE(store->ApBlocks("office").empty());
  auto jobs = store->ClaimJobs("office", "w", 10.0, 60.0);
  const locate::ApBlock a{"00:11:22:33:44:55", 1, 1.7e9, 1.7e9, 3};
  const locate::ApBlock b{"00:11:22:33:44:66", 2, 1.6e9 + 0.25, 1.7e9 + 0.5, 7};
  store->PublishMap("office", {}, "w", jobs, {a, b});
  std::vector<locate::ApBlock> got = store->ApBlocks("office");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].bssid, a.bssid);
  EXPECT_EQ(got[1].bssid, b.bssid);
  EXPECT_EQ(got[1].block_count, 2);
  EXPECT_EQ(got[1].block_first_s, 1.6e9 + 0.25);  // bit-exact
  EXPECT_EQ(got[1].block_last_s, 1.7e9 + 0.5);
  EXPECT_EQ(got[1].forget_through_batch, 7);
  EXPECT_TRUE(store->ApBlocks("lab").empty());
  // A later publish replaces a's state and leaves b's.
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -51, 1.0)}));
  jobs = store->ClaimJobs("office", "w", 20.0, 60.0);
  store->PublishMap("office", {}, "w", jobs, {{a.bssid, 2, 1.7e9, 1.8e9, 9}});
  got = store->ApBlocks("office");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].block_count, 2);
  EXPECT_EQ(got[0].block_last_s, 1.8e9);
  EXPECT_EQ(got[0].forget_through_batch, 9);
  EXPECT_EQ(got[1].forget_through_batch, 7);
  // A block breaking its CHECK (no blocks counted) is refused, and nothing of that publish stays.
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:55", -52, 1.0)}));
  jobs = store->ClaimJobs("office", "w", 30.0, 60.0);
  EXPECT_THROW(store->PublishMap("office", {}, "w", jobs, {{a.bssid, 0, 1.0, 1.0, 0}}), StoreError);
  EXPECT_EQ(store->ApBlocks("office")[0].block_count, 2);
  EXPECT_EQ(store->Status("office").pending_jobs, 1u);
}

// Keys are listed (never the key itself) and revoked; a revoked key is still found, with its
// revocation time (the server refuses it), and revoking it again keeps the first time.
TEST_P(StoreContract, KeysAreListedAndRevoked) {
  auto store = Open();
  const KeyInfo a = store->AddKey(Sha256Hex("a"), "ops", Role::kAdmin, 10.0);
  const KeyInfo b = store->AddKey(Sha256Hex("b"), "phone", Role::kContributor, 20.5);
  EXPECT_EQ(a.created_s, 10.0);
  EXPECT_FALSE(a.revoked());
  std::vector<KeyInfo> keys = store->Keys();
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].key_id, a.key_id);
  EXPECT_EQ(keys[1].name, "phone");
  EXPECT_EQ(keys[1].role, Role::kContributor);
  EXPECT_EQ(keys[1].created_s, 20.5);
  EXPECT_FALSE(keys[1].revoked());
  const std::optional<KeyInfo> revoked = store->RevokeKey(b.key_id, 30.25);
  ASSERT_TRUE(revoked);
  EXPECT_EQ(revoked->revoked_s, 30.25);
  EXPECT_EQ(store->RevokeKey(b.key_id, 40.0)->revoked_s, 30.25);  // the first time stays
  EXPECT_FALSE(store->RevokeKey(b.key_id + 100, 40.0));
  const std::optional<KeyInfo> found = store->FindKey(Sha256Hex("b"));
  ASSERT_TRUE(found);
  EXPECT_TRUE(found->revoked());
  EXPECT_FALSE(store->FindKey(Sha256Hex("a"))->revoked());
  keys = store->Keys();
  EXPECT_FALSE(keys[0].revoked());
  EXPECT_EQ(keys[1].revoked_s, 30.25);
  EXPECT_TRUE(store->ContributorExists(b.contributor_id));  // its contributor stays
}

TEST_P(StoreContract, EraseContributorRemovesRowsAndDirtiesTheirAps) {
  auto store = Open();
  store->CreateSite({.id = "office"});
  const KeyInfo a = store->AddKey(Sha256Hex("a"), "a", Role::kContributor, 1.0);
  const KeyInfo b = store->AddKey(Sha256Hex("b"), "b", Role::kContributor, 1.0);
  const auto batch_a = store->AddBatch(Batch(a.contributor_id, {Row("00:11:22:33:44:55", -50, 1)}));
  store->AddBatch(Batch(b.contributor_id, {Row("00:11:22:33:44:66", -50, 1)}));
  const auto jobs = store->ClaimJobs("office", "w", 10.0, 60.0);
  store->PublishMap("office", {}, "w", jobs);
  ASSERT_EQ(store->Status("office").pending_jobs, 0u);
  const EraseOutcome out = store->EraseContributor(a.contributor_id, 11.0);
  EXPECT_EQ(out.measurements, 1u);
  EXPECT_EQ(out.batches, 1u);
  EXPECT_EQ(store->Status("office").measurements, 1u);
  EXPECT_EQ(store->Status("office").pending_jobs, 1u);  // a's BSSID is re-estimated
  EXPECT_FALSE(store->FindBatch("office", batch_a.batch_id));
  EXPECT_TRUE(store->ContributorExists(a.contributor_id));
}

TEST_P(StoreContract, EightRacingRetriesWithOneKeyStoreOnce) {
  auto store = Open();
  store->CreateSite({.id = "office"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  std::vector<BatchOutcome> outcomes(8);
  std::barrier start(static_cast<std::ptrdiff_t>(outcomes.size()));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < outcomes.size(); ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      outcomes[t] = store->AddBatch(
          Batch(k.contributor_id, {Row("00:11:22:33:44:55", -50, 1.0)}, "same-key"));
    });
  }
  for (auto& t : threads) t.join();
  int fresh = 0;
  for (const BatchOutcome& o : outcomes) {
    fresh += o.replayed ? 0 : 1;
    EXPECT_EQ(o.batch_id, outcomes[0].batch_id);
  }
  EXPECT_EQ(fresh, 1);
  EXPECT_EQ(store->Status("office").measurements, 1u);
}

INSTANTIATE_TEST_SUITE_P(Stores, StoreContract, ::testing::Values("sqlite", "postgres"),
                         [](const auto& p) { return p.param; });

// --- PostgreSQL only -----------------------------------------------------------------------------

class Postgres : public ::testing::Test {
 protected:
  void SetUp() override {
    if (SocketDir() == nullptr) {
      GTEST_SKIP() << "no test cluster: run through tests/storage/with_pg_cluster.sh";
    }
    conninfo_ = FreshDatabase();
  }
  std::string conninfo_;
};

TEST_F(Postgres, ConcurrentStartsMigrateOnce) {
  std::vector<std::thread> threads;
  std::atomic<int> opened{0};
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&] {
      auto store = OpenPostgresStore(conninfo_, {.connections = 1});
      ++opened;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(opened.load(), 4);
  EXPECT_EQ(PostgresSchemaVersion(conninfo_), KnownSchemaVersion());
  EXPECT_EQ(Scalar(conninfo_, "SELECT COUNT(*) FROM schema_migrations"),
            static_cast<std::size_t>(KnownSchemaVersion()));
  // The CHECK constraints are there (a few of them by name of their column).
  EXPECT_GE(Scalar(conninfo_,
                   "SELECT COUNT(*) FROM information_schema.check_constraints "
                   "WHERE constraint_schema = 'public' AND check_clause NOT LIKE '%IS NOT NULL%'"),
            15u);
}

TEST_F(Postgres, NewerSchemaAndBadConninfoAreRefused) {
  { auto store = OpenPostgresStore(conninfo_); }
  {
    pqxx::connection c(conninfo_);
    pqxx::work tx(c);
    tx.exec("INSERT INTO schema_migrations (version, applied_s) VALUES (99, 0)");
    tx.commit();
  }
  EXPECT_THROW(OpenPostgresStore(conninfo_), StoreError);
  EXPECT_THROW(OpenPostgresStore(std::string("host=") + SocketDir() + " dbname=no_such_db"),
               StoreError);
}

// A session the server ended (as in a database restart) is replaced on the next call.
TEST_F(Postgres, SessionEndedByTheServerIsReconnected) {
  auto store = OpenPostgresStore(conninfo_, {.connections = 1});
  store->CreateSite({.id = "office"});
  {
    pqxx::connection admin(conninfo_);
    pqxx::work tx(admin);
    const pqxx::result r = tx.exec(
        "SELECT pg_terminate_backend(pid) FROM pg_stat_activity "
        "WHERE datname = current_database() AND pid <> pg_backend_pid()");
    ASSERT_EQ(r.size(), 1u);  // the store's one session
  }
  EXPECT_TRUE(store->FindSite("office"));
  EXPECT_EQ(store->Sites().size(), 1u);
}

// Two submissions of one idempotency key at the same instant, 20 times: exactly one stores its
// rows, the other replays the first's outcome.
TEST_F(Postgres, IdempotencyUnderTwoConcurrentSubmissions) {
  auto store_a = OpenPostgresStore(conninfo_);  // two "servers"
  auto store_b = OpenPostgresStore(conninfo_);
  store_a->CreateSite({.id = "office"});
  const KeyInfo k = store_a->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  const std::vector<Measurement> rows = {Row("00:11:22:33:44:55", -50, 1.0),
                                         Row("00:11:22:33:44:66", -60, 2.0)};
  constexpr int kRounds = 20;
  int replays = 0;
  for (int round = 0; round < kRounds; ++round) {
    const std::string key = "key-" + std::to_string(round);
    std::barrier start(2);
    BatchOutcome out_a, out_b;
    std::thread ta([&] {
      start.arrive_and_wait();
      out_a = store_a->AddBatch(Batch(k.contributor_id, rows, key));
    });
    std::thread tb([&] {
      start.arrive_and_wait();
      out_b = store_b->AddBatch(Batch(k.contributor_id, rows, key));
    });
    ta.join();
    tb.join();
    EXPECT_NE(out_a.replayed, out_b.replayed) << key;
    EXPECT_EQ(out_a.batch_id, out_b.batch_id) << key;
    EXPECT_EQ(out_a.accepted, 2u);
    EXPECT_EQ(out_b.accepted, 2u);
    EXPECT_FALSE(out_a.idempotency_conflict || out_b.idempotency_conflict);
    replays += (out_a.replayed ? 1 : 0) + (out_b.replayed ? 1 : 0);
  }
  EXPECT_EQ(replays, kRounds);
  EXPECT_EQ(store_a->Status("office").batches, static_cast<std::size_t>(kRounds));
  EXPECT_EQ(store_a->Status("office").measurements, static_cast<std::size_t>(2 * kRounds));
}

// A site row or a job row locked by another transaction is skipped, not waited for.
TEST_F(Postgres, ClaimSkipsLockedRowsWithoutWaiting) {
  auto store = OpenPostgresStore(conninfo_);
  store->CreateSite({.id = "office"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  store->AddBatch(Batch(k.contributor_id,
                        {Row("00:11:22:33:44:55", -50, 1.0), Row("00:11:22:33:44:66", -60, 1.0)}));
  pqxx::connection other(conninfo_);
  {
    pqxx::work tx(other);
    tx.exec("SELECT id FROM sites WHERE id = 'office' FOR NO KEY UPDATE");
    EXPECT_TRUE(store->ClaimJobs("office", "w1", 10.0, 60.0).empty());  // would block if waited
  }                                                                     // rolled back
  {
    pqxx::work tx(other);
    tx.exec("SELECT bssid FROM jobs WHERE bssid = '00:11:22:33:44:55' FOR UPDATE");
    const auto claimed = store->ClaimJobs("office", "w1", 10.0, 60.0);
    ASSERT_EQ(claimed.size(), 1u);
    EXPECT_EQ(claimed[0].bssid, "00:11:22:33:44:66");
  }
  // The skipped job is the owner's at its next claim.
  EXPECT_EQ(store->ClaimJobs("office", "w1", 11.0, 60.0).size(), 2u);
  // A batch while the lease is held bumps the generation and keeps the lease: no other worker
  // gets the site, and the holder's publish leaves that job pending and free.
  const auto jobs = store->ClaimJobs("office", "w1", 12.0, 60.0);
  store->AddBatch(Batch(k.contributor_id, {Row("00:11:22:33:44:66", -61, 2.0)}));
  EXPECT_TRUE(store->ClaimJobs("office", "w2", 13.0, 60.0).empty());
  store->PublishMap("office", {}, "w1", jobs);
  EXPECT_EQ(store->Status("office").pending_jobs, 1u);
  EXPECT_EQ(store->ClaimJobs("office", "w2", 14.0, 60.0).size(), 1u);
}

// 4 workers claim 12 sites at once, 10 times: every pending job goes to exactly one of them,
// and a site never to two.
TEST_F(Postgres, ConcurrentWorkersClaimEachJobOnce) {
  auto setup = OpenPostgresStore(conninfo_);
  const KeyInfo k = setup->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  constexpr int kSites = 12, kWorkers = 4;
  for (int s = 0; s < kSites; ++s) {
    const std::string site = "site" + std::to_string(s);
    setup->CreateSite({.id = site});
  }
  std::vector<std::unique_ptr<Store>> stores;
  const std::vector<std::string> owners = {"w0", "w1", "w2", "w3"};
  for (int w = 0; w < kWorkers; ++w) stores.push_back(OpenPostgresStore(conninfo_));
  for (int round = 0; round < 10; ++round) {
    std::size_t expected_jobs = 0;
    for (int s = 0; s < kSites; ++s) {
      std::vector<Measurement> rows;
      for (int b = 0; b <= s % 4; ++b) {
        rows.push_back(Row(std::string("00:11:22:33:44:1") + static_cast<char>('0' + b), -50, 1.0));
      }
      expected_jobs += rows.size();
      setup->AddBatch(Batch(k.contributor_id, rows, {}, "body", SiteName(s)));
    }
    std::vector<std::map<std::string, std::vector<ClaimedJob>>> claims(kWorkers);
    std::barrier start(kWorkers);
    std::vector<std::thread> threads;
    const double now_s = 1000.0 * (round + 1);
    for (int w = 0; w < kWorkers; ++w) {
      threads.emplace_back([&, w] {
        start.arrive_and_wait();
        for (const std::string& site :
             stores[static_cast<std::size_t>(w)]->SitesWithPendingJobs()) {
          auto jobs = stores[static_cast<std::size_t>(w)]->ClaimJobs(
              site, owners[static_cast<std::size_t>(w)], now_s, 60.0);
          if (!jobs.empty()) claims[static_cast<std::size_t>(w)][site] = std::move(jobs);
        }
      });
    }
    for (auto& t : threads) t.join();
    std::map<std::string, int> claims_of_site;
    std::set<std::string> jobs_seen;
    std::size_t claimed = 0;
    for (int w = 0; w < kWorkers; ++w) {
      for (const auto& [site, jobs] : claims[static_cast<std::size_t>(w)]) {
        ++claims_of_site[site];
        for (const ClaimedJob& j : jobs) {
          EXPECT_TRUE(jobs_seen.insert(site + "/" + j.bssid).second) << "claimed twice";
          ++claimed;
        }
      }
    }
    EXPECT_EQ(claimed, expected_jobs) << "round " << round;
    EXPECT_EQ(claims_of_site.size(), static_cast<std::size_t>(kSites));
    for (const auto& [site, n] : claims_of_site) EXPECT_EQ(n, 1) << site;
    // Complete them all for the next round.
    for (int w = 0; w < kWorkers; ++w) {
      for (const auto& [site, jobs] : claims[static_cast<std::size_t>(w)]) {
        stores[static_cast<std::size_t>(w)]->PublishMap(site, {},
                                                        owners[static_cast<std::size_t>(w)], jobs);
      }
    }
    ASSERT_TRUE(setup->SitesWithPendingJobs().empty());
  }
}

// A worker that claimed and died: after its lease (real time, 1 s) a MapWorker reclaims the
// site and publishes; the dead worker's late publish changes nothing.
TEST_F(Postgres, ExpiredLeaseIsReclaimedByAnotherWorker) {
  auto store = OpenPostgresStore(conninfo_);
  store->CreateSite({.id = "office"});
  const KeyInfo k = store->AddKey(Sha256Hex("k"), "a", Role::kContributor, 1.0);
  const locate::Survey survey = locate::SimulateSurvey({});
  store->AddBatch(Batch(k.contributor_id, survey.measurements));
  const auto dead = store->ClaimJobs("office", "dead", server::UnixNowS(), 1.0);
  ASSERT_FALSE(dead.empty());
  server::MapWorker live(*store, {.owner = "live", .lease_s = 600.0, .locate_threads = 1});
  EXPECT_EQ(live.RunOnce(), 0u);  // the lease is held
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  EXPECT_EQ(live.RunOnce(), 1u);
  EXPECT_EQ(store->Status("office").pending_jobs, 0u);
  const std::vector<formats::ApRecord> map = store->Map("office");
  ASSERT_GE(map.size(), 6u);
  store->PublishMap("office", {}, "dead", dead);  // too late: not the lease holder
  EXPECT_EQ(store->Map("office").size(), map.size());
}

// Runs one MapWorker until no job is left (what `apmap worker --once` does); publishes.
std::size_t RunUntilNoJobs(Store& store, const std::string& owner) {
  server::MapWorker worker(store, {.owner = owner, .lease_s = 600.0, .locate_threads = 1});
  std::size_t published = 0;
  while (!store.SitesWithPendingJobs().empty()) {
    const std::size_t n = worker.RunOnce();
    published += n;
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return published;
}

// The acceptance check: 1 worker and 3 concurrent workers (own sessions, as on 3 hosts, with
// batches still arriving while they work) give the same map, and that map is `apmap locate`
// (LocateSettings{}) on each site's stored measurements, positions within 1 cm.
TEST_F(Postgres, OneWorkerAndThreeWorkersGiveTheSameMap) {
  constexpr int kSites = 3;
  const std::string conninfo_3 = FreshDatabase();
  auto one = OpenPostgresStore(conninfo_);
  auto three = OpenPostgresStore(conninfo_3);
  std::vector<std::vector<NewBatch>> batches(kSites);
  for (Store* s : {one.get(), three.get()}) {
    const KeyInfo k = s->AddKey(Sha256Hex("k"), "phone", Role::kContributor, 1.0);
    for (int site = 0; site < kSites; ++site) {
      s->CreateSite({.id = SiteName(site)});
      const locate::Survey survey =
          locate::SimulateSurvey({.seed = 2011u + static_cast<unsigned>(site)});
      batches[static_cast<std::size_t>(site)].clear();
      for (std::size_t at = 0; at < survey.measurements.size(); at += 500) {
        const std::size_t end = std::min(at + 500, survey.measurements.size());
        batches[static_cast<std::size_t>(site)].push_back(
            Batch(k.contributor_id,
                  std::vector<Measurement>(survey.measurements.begin() + static_cast<long>(at),
                                           survey.measurements.begin() + static_cast<long>(end)),
                  {}, "body", SiteName(site)));
      }
    }
  }
  // One worker, after all batches.
  for (const auto& site_batches : batches) {
    for (const NewBatch& b : site_batches) one->AddBatch(b);
  }
  EXPECT_GE(RunUntilNoJobs(*one, "solo"), static_cast<std::size_t>(kSites));
  // Three workers, the first half of every site's batches before they start, the rest while
  // they run.
  for (const auto& site_batches : batches) {
    for (std::size_t i = 0; i < site_batches.size() / 2; ++i) three->AddBatch(site_batches[i]);
  }
  std::atomic<bool> ingest_done{false};
  std::vector<std::size_t> published_by(3, 0);  // each slot written by its own thread only
  std::vector<std::thread> workers;
  const std::vector<std::string> hosts = {"host0", "host1", "host2"};
  for (int w = 0; w < 3; ++w) {
    workers.emplace_back([&, w] {
      auto host = OpenPostgresStore(conninfo_3, {.connections = 1});
      const auto i = static_cast<std::size_t>(w);
      do {
        published_by[i] += RunUntilNoJobs(*host, hosts[i]);
      } while (!ingest_done.load());
      published_by[i] += RunUntilNoJobs(*host, hosts[i]);
    });
  }
  for (const auto& site_batches : batches) {
    for (std::size_t i = site_batches.size() / 2; i < site_batches.size(); ++i) {
      three->AddBatch(site_batches[i]);
    }
  }
  ingest_done = true;
  for (auto& t : workers) t.join();
  std::cout << "publishes by host0/host1/host2: " << published_by[0] << "/" << published_by[1]
            << "/" << published_by[2] << '\n';
  EXPECT_GE(published_by[0] + published_by[1] + published_by[2], static_cast<std::size_t>(kSites));
  for (int site = 0; site < kSites; ++site) {
    const std::string id = SiteName(site);
    EXPECT_EQ(three->Status(id).pending_jobs, 0u);
    const std::vector<formats::ApRecord> a = one->Map(id), b = three->Map(id);
    const std::vector<formats::ApRecord> expected = formats::ToApRecords(
        locate::LocateAccessPoints(three->SiteMeasurements(id), locate::LocateSettings{}).aps);
    ASSERT_GE(a.size(), 6u) << id;
    ASSERT_EQ(a.size(), b.size()) << id;
    ASSERT_EQ(b.size(), expected.size()) << id;
    std::map<std::string, formats::ApRecord> by_bssid;
    for (const auto& e : expected) by_bssid[e.bssid] = e;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].bssid, b[i].bssid);
      ASSERT_TRUE(by_bssid.count(b[i].bssid)) << b[i].bssid;
      const formats::ApRecord& e = by_bssid[b[i].bssid];
      EXPECT_EQ(a[i].method, b[i].method) << id << " " << a[i].bssid;
      EXPECT_EQ(a[i].n_meas, b[i].n_meas) << id << " " << a[i].bssid;
      EXPECT_EQ(b[i].n_meas, e.n_meas) << id << " " << a[i].bssid;
      EXPECT_NEAR(a[i].x_m, b[i].x_m, 0.01) << id << " " << a[i].bssid;
      EXPECT_NEAR(a[i].y_m, b[i].y_m, 0.01) << id << " " << a[i].bssid;
      EXPECT_NEAR(b[i].x_m, e.x_m, 0.01) << id << " " << a[i].bssid;
      EXPECT_NEAR(b[i].y_m, e.y_m, 0.01) << id << " " << a[i].bssid;
    }
  }
}

}  // namespace
}  // namespace apmap::storage
