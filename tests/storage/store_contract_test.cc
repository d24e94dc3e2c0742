// The Store contract (src/apmap/storage/store.h): what every store promises, as one suite
// value-parametrised over a store factory. It always runs on SQLite (apmap_storage_tests,
// compiled with APMAP_CONTRACT_SQLITE) and on PostgreSQL when the throwaway cluster is there
// (apmap_postgres_tests, compiled with APMAP_CONTRACT_POSTGRES, run by ctest storage.postgres
// through with_pg_cluster.sh, which skips only when the server binaries are absent; run
// without the cluster, the PostgreSQL cases skip with a message).
//
// Migrations on a fresh store and re-open with bit-exact doubles, a newer schema refused, CHECK
// rollback of a whole batch, idempotency (also 8 racing retries of one key), leases, reclaim
// and generations, the moved-AP block state stored with the map, keys listed and revoked,
// erasure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <barrier>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "apmap/storage/key_hash.h"
#include "apmap/storage/sqlite_store.h"
#include "apmap/storage/store.h"
#include "store_test_rows.h"

#if defined(APMAP_CONTRACT_SQLITE)
#include <sqlite3.h>
#endif
#if defined(APMAP_CONTRACT_POSTGRES)
#include "apmap/storage/postgres_store.h"
#include "pg_test_cluster.h"
#endif

namespace apmap::storage {
namespace {

using test_util::Batch;
using test_util::Row;

// One kind of store for the contract: a fresh, empty store per test.
class StoreFactory {
 public:
  virtual ~StoreFactory() = default;
  // Makes the empty store's place for test `name`; a reason to skip instead, or "".
  virtual std::string Prepare(const std::string& name) = 0;
  virtual std::unique_ptr<Store> Open() = 0;
  virtual int SchemaVersion() = 0;
  // The store's own record of the applied migrations, one row each (nullopt: it has none).
  virtual std::optional<std::size_t> MigrationRecords() { return std::nullopt; }
  // Marks the store as migrated by an apmap that knows more migrations.
  virtual void PretendNewerSchema() = 0;
  virtual void Remove() {}
};

#if defined(APMAP_CONTRACT_SQLITE)
class SqliteFactory final : public StoreFactory {
 public:
  std::string Prepare(const std::string& name) override {
    dir_ = std::filesystem::temp_directory_path() /
           ("apmap_contract_" + std::to_string(getpid()) + "_" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    return {};
  }
  std::unique_ptr<Store> Open() override { return OpenSqliteStore(dir_ / "apmap.db"); }
  int SchemaVersion() override { return SqliteSchemaVersion(dir_ / "apmap.db"); }
  void PretendNewerSchema() override {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir_ / "apmap.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 99", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  void Remove() override { std::filesystem::remove_all(dir_); }

 private:
  std::filesystem::path dir_;
};
#endif

#if defined(APMAP_CONTRACT_POSTGRES)
class PostgresFactory final : public StoreFactory {
 public:
  std::string Prepare(const std::string&) override {
    if (test_util::SocketDir() == nullptr) return test_util::kNoClusterMessage;
    conninfo_ = test_util::FreshDatabase();
    return {};
  }
  std::unique_ptr<Store> Open() override { return OpenPostgresStore(conninfo_); }
  int SchemaVersion() override { return PostgresSchemaVersion(conninfo_); }
  std::optional<std::size_t> MigrationRecords() override {
    return test_util::Scalar(conninfo_, "SELECT COUNT(*) FROM schema_migrations");
  }
  void PretendNewerSchema() override {
    pqxx::connection c(conninfo_);
    pqxx::work tx(c);
    tx.exec("INSERT INTO schema_migrations (version, applied_s) VALUES (99, 0)");
    tx.commit();
  }

 private:
  std::string conninfo_;
};
#endif

struct StoreKind {
  const char* name;
  std::unique_ptr<StoreFactory> (*make)();
};

// What GoogleTest prints for the parameter (and so what ctest's test names end with).
void PrintTo(const StoreKind& kind, std::ostream* out) { *out << kind.name; }

class StoreContract : public ::testing::TestWithParam<StoreKind> {
 protected:
  void SetUp() override {
    factory_ = GetParam().make();
    const std::string skip =
        factory_->Prepare(::testing::UnitTest::GetInstance()->current_test_info()->name());
    if (!skip.empty()) GTEST_SKIP() << skip;
  }
  void TearDown() override { factory_->Remove(); }
  std::unique_ptr<Store> Open() { return factory_->Open(); }
  int SchemaVersion() { return factory_->SchemaVersion(); }
  std::unique_ptr<StoreFactory> factory_;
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
  if (const std::optional<std::size_t> records = factory_->MigrationRecords()) {
    EXPECT_EQ(*records, static_cast<std::size_t>(KnownSchemaVersion()));  // one row each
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

TEST_P(StoreContract, NewerSchemaIsRefused) {
  { auto store = Open(); }
  factory_->PretendNewerSchema();
  EXPECT_THROW(Open(), StoreError);
}

// The stores this binary was built for (at least one).
const StoreKind kStores[] = {
#if defined(APMAP_CONTRACT_SQLITE)
    {"sqlite", [] { return std::unique_ptr<StoreFactory>(std::make_unique<SqliteFactory>()); }},
#endif
#if defined(APMAP_CONTRACT_POSTGRES)
    {"postgres", [] { return std::unique_ptr<StoreFactory>(std::make_unique<PostgresFactory>()); }},
#endif
};

INSTANTIATE_TEST_SUITE_P(Stores, StoreContract, ::testing::ValuesIn(kStores),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace apmap::storage
