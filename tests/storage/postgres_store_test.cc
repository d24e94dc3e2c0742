// What only the PostgreSQL store does, against a throwaway cluster (run by
// tests/storage/with_pg_cluster.sh, which sets APMAP_TEST_PG_SOCKET_DIR; without it every test
// skips): concurrent migrations, a bad conninfo, a session the server ended, idempotency under
// two concurrent submissions of one key, SKIP LOCKED claiming by concurrent workers, lease
// expiry and reclaim, and the map of 1 worker against the map of 3 concurrent workers (and
// against `apmap locate` on the stored measurements), positions within 1 cm. The Store
// contract both stores keep is store_contract_test.cc, compiled into this binary for
// PostgreSQL (and into apmap_storage_tests for SQLite).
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
#include "pg_test_cluster.h"
#include "store_test_rows.h"

namespace apmap::storage {
namespace {

using test_util::Batch;
using test_util::Conninfo;
using test_util::FreshDatabase;
using test_util::Row;
using test_util::Scalar;
using test_util::SiteName;
using test_util::SocketDir;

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

// (A newer schema is refused: the contract's NewerSchemaIsRefused.)
TEST_F(Postgres, BadConninfoIsRefused) {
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
