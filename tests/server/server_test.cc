// The server in-process on a free port, spoken to with httplib::Client: auth and roles, limits,
// idempotency, row rejection, a corpus of bad bodies and a seeded fuzz of good ones, the served
// map against `apmap locate` on the stored measurements, the ichnaea round trip.
#include "apmap/server/server.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/survey_simulator.h"
#include "apmap/server/site_frame.h"
#include "apmap/storage/key_hash.h"
#include "apmap/storage/sqlite_store.h"
#include "test_data.h"

// Last: <httplib.h> pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace apmap::server {
namespace {

using nlohmann::json;

constexpr const char* kCsvHeader = "t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device\n";

std::string Csv(const std::vector<Measurement>& rows) {
  std::ostringstream out;
  formats::WriteMeasurements(out, rows);
  return out.str();
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(ServerOptions{}); }

  void Start(ServerOptions o) {
    dir_ = std::filesystem::temp_directory_path() /
           ("apmap_server_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    store_.reset();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    store_ = storage::OpenSqliteStore(dir_ / "apmap.db");
    admin_ = AddKey("root", storage::Role::kAdmin);
    alice_ = AddKey("alice", storage::Role::kContributor);
    bob_ = AddKey("bob", storage::Role::kContributor);
    reader_ = AddKey("viewer", storage::Role::kReader);
    o.host = "127.0.0.1";
    o.port = 0;
    o.threads = 4;
    o.worker.poll_s = 0.1;
    o.worker.locate_threads = 1;
    server_ = std::make_unique<Server>(*store_, o);
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Run(); });
    auto c = Client();
    for (int i = 0; i < 100 && !c.Get("/healthz"); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  void Stop() {
    if (server_) server_->Stop();
    if (thread_.joinable()) thread_.join();
    server_.reset();
  }

  void TearDown() override {
    Stop();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  std::string AddKey(const std::string& name, storage::Role role) {
    const std::string key = storage::NewApiKey();
    const auto info = store_->AddKey(storage::Sha256Hex(key), name, role, 0.0);
    contributor_of_[key] = info.contributor_id;
    return key;
  }

  httplib::Client Client() {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(120, 0);
    return c;
  }

  static httplib::Headers Auth(const std::string& key) {
    return {{"Authorization", "Bearer " + key}};
  }

  void CreateSite(const std::string& id, double lat = 55.7105, double lon = 13.2100,
                  double rotation_deg = 0.0) {
    auto c = Client();
    const json body = {
        {"id", id}, {"origin", {{"lat", lat}, {"lon", lon}}}, {"rotation_deg", rotation_deg}};
    auto r = c.Post("/v1/sites", Auth(admin_), body.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
  }

  httplib::Result PostCsv(const std::string& key, const std::string& body,
                          const std::string& idempotency_key = {},
                          const std::string& site = "office") {
    auto c = Client();
    httplib::Headers h = Auth(key);
    if (!idempotency_key.empty()) h.emplace("Idempotency-Key", idempotency_key);
    return c.Post(("/v1/sites/" + site + "/measurements").c_str(), h, body, "text/csv");
  }

  json Status(const std::string& site = "office") {
    auto c = Client();
    auto r = c.Get(("/v1/sites/" + site + "/status").c_str(), Auth(reader_));
    EXPECT_TRUE(r);
    return json::parse(r->body);
  }

  // Waits (bounded) until every job is done.
  void WaitForMap(const std::string& site = "office") {
    for (int i = 0; i < 1200; ++i) {
      if (Status(site)["pending_jobs"] == 0) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    FAIL() << "jobs still pending after 120 s";
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::Store> store_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::string admin_, alice_, bob_, reader_;
  std::map<std::string, std::int64_t> contributor_of_;
};

std::vector<Measurement> FewRows() {
  std::vector<Measurement> rows;
  for (int i = 0; i < 5; ++i) {
    Measurement m;
    m.t_s = 1000.0 + i;
    m.bssid = "00:1a:1e:00:10:0" + std::to_string(i % 3);
    m.ssid = "office";
    m.freq_mhz = 2412;
    m.rssi_dbm = -50.0 - i;
    m.x_m = 1.0 * i;
    m.y_m = 2.0;
    m.e_m = 0.5;
    m.device = "phone";
    rows.push_back(m);
  }
  return rows;
}

TEST_F(ServerTest, KeysAndRoles) {
  CreateSite("office");
  auto c = Client();
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  r = c.Get("/v1/sites/office/status");
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer");
  r = c.Get("/v1/sites/office/status", Auth("not-a-key"));
  EXPECT_EQ(r->status, 401);
  r = c.Get(("/v1/sites/office/status?key=" + reader_).c_str());
  EXPECT_EQ(r->status, 200);
  r = PostCsv(reader_, Csv(FewRows()));
  EXPECT_EQ(r->status, 403);
  r = c.Get("/v1/sites/office/aps", Auth(alice_));
  EXPECT_EQ(r->status, 403);
  r = c.Get("/v1/sites/office/measurements", Auth(reader_));
  EXPECT_EQ(r->status, 403);  // raw measurements: admins only
  r = c.Post("/v1/sites", Auth(alice_), R"({"id":"x","origin":{"lat":1,"lon":2}})",
             "application/json");
  EXPECT_EQ(r->status, 403);
  r = c.Get("/v1/sites/nowhere/status", Auth(reader_));
  EXPECT_EQ(r->status, 404);
  // The connection stays usable after a refused POST with a body (the body is drained).
  r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

// Key listing and revocation, site listing (admin routes; docs/server.md "Keys and sites").
TEST_F(ServerTest, KeysAreListedAndRevokedAndSitesListed) {
  CreateSite("office");
  CreateSite("lab", 55.70, 13.19, 15.0);
  auto c = Client();
  // Sites: any key; the frames as POST /v1/sites took them.
  EXPECT_EQ(c.Get("/v1/sites")->status, 401);
  for (const std::string& key : {reader_, alice_, admin_}) {
    auto r = c.Get("/v1/sites", Auth(key));
    ASSERT_EQ(r->status, 200) << r->body;
    const json sites = json::parse(r->body)["sites"];
    ASSERT_EQ(sites.size(), 2u);
    EXPECT_EQ(sites[0]["id"], "lab");  // by id
    EXPECT_EQ(sites[0]["rotation_deg"], 15.0);
    EXPECT_EQ(sites[0]["origin"]["lat"], 55.70);
    EXPECT_EQ(sites[1]["id"], "office");
    EXPECT_EQ(sites[1]["extent_m"], 5000.0);
  }
  // Keys: admins only, never the key or its hash.
  EXPECT_EQ(c.Get("/v1/keys", Auth(reader_))->status, 403);
  EXPECT_EQ(c.Get("/v1/keys", Auth(alice_))->status, 403);
  auto r = c.Get("/v1/keys", Auth(admin_));
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->body.find(bob_), std::string::npos);
  EXPECT_EQ(r->body.find(storage::Sha256Hex(bob_)), std::string::npos);
  json keys = json::parse(r->body)["keys"];
  ASSERT_EQ(keys.size(), 4u);
  std::int64_t bob_key = 0;
  for (const json& k : keys) {
    EXPECT_TRUE(k["revoked_s"].is_null());
    if (k["name"] == "bob") {
      bob_key = k["id"].get<std::int64_t>();
      EXPECT_EQ(k["role"], "contributor");
      EXPECT_EQ(k["contributor"], contributor_of_[bob_]);
    }
  }
  ASSERT_GT(bob_key, 0);
  // Bob's key works, is revoked, and from then on gets 401 on every route and in both forms.
  ASSERT_EQ(PostCsv(bob_, Csv(FewRows()))->status, 202);
  const std::string path = "/v1/keys/" + std::to_string(bob_key);
  EXPECT_EQ(c.Delete(path.c_str(), Auth(reader_))->status, 403);
  EXPECT_EQ(c.Delete(path.c_str(), Auth(bob_))->status, 403);
  auto d = c.Delete(path.c_str(), Auth(admin_));
  ASSERT_EQ(d->status, 200) << d->body;
  const json revoked = json::parse(d->body);
  EXPECT_EQ(revoked["id"], bob_key);
  ASSERT_TRUE(revoked["revoked_s"].is_number());
  auto refused = PostCsv(bob_, Csv(FewRows()));
  EXPECT_EQ(refused->status, 401);
  EXPECT_EQ(refused->get_header_value("WWW-Authenticate"), "Bearer");
  EXPECT_NE(refused->body.find("revoked"), std::string::npos) << refused->body;
  EXPECT_EQ(c.Get(("/v1/sites?key=" + bob_).c_str())->status, 401);
  auto ichnaea =
      c.Post(("/v2/geosubmit?key=" + bob_).c_str(), R"({"items":[]})", "application/json");
  EXPECT_EQ(ichnaea->status, 401);
  EXPECT_EQ(json::parse(ichnaea->body)["error"]["code"], 401);
  // Revoking again keeps the first time; an unknown id is 404; the list shows the revocation.
  auto again = c.Delete(path.c_str(), Auth(admin_));
  ASSERT_EQ(again->status, 200);
  EXPECT_EQ(json::parse(again->body)["revoked_s"], revoked["revoked_s"]);
  EXPECT_EQ(c.Delete("/v1/keys/999", Auth(admin_))->status, 404);
  keys = json::parse(c.Get("/v1/keys", Auth(admin_))->body)["keys"];
  for (const json& k : keys) {
    EXPECT_EQ(k["revoked_s"].is_null(), k["id"] != bob_key) << k.dump();
  }
  // What bob sent stays (erasure is separate: DELETE /v1/contributors/{id}).
  EXPECT_EQ(Status()["measurements"], 5);
}

TEST_F(ServerTest, BatchIsAcknowledgedAfterCommitAndIdempotent) {
  CreateSite("office");
  const std::string body = Csv(FewRows());
  auto r1 = PostCsv(alice_, body, "walk-1");
  ASSERT_TRUE(r1);
  ASSERT_EQ(r1->status, 202) << r1->body;
  const json a = json::parse(r1->body);
  EXPECT_EQ(a["accepted"], 5);
  EXPECT_EQ(a["rejected"], 0);
  auto r2 = PostCsv(alice_, body, "walk-1");
  ASSERT_EQ(r2->status, 202);
  EXPECT_EQ(json::parse(r2->body), a);     // the same answer
  EXPECT_EQ(Status()["measurements"], 5);  // stored once
  EXPECT_EQ(Status()["batches"], 1);
  auto r3 = PostCsv(alice_, Csv({FewRows()[0]}), "walk-1");
  EXPECT_EQ(r3->status, 422);
  EXPECT_EQ(Status()["measurements"], 5);
  // Batches: its contributor and admins may read it, others not.
  auto c = Client();
  const std::string path = "/v1/sites/office/batches/" + std::to_string(a["batch"].get<int>());
  EXPECT_EQ(c.Get(path.c_str(), Auth(bob_))->status, 403);
  EXPECT_EQ(c.Get(path.c_str(), Auth(admin_))->status, 200);
  WaitForMap();
  auto b = c.Get(path.c_str(), Auth(alice_));
  ASSERT_EQ(b->status, 200);
  const json batch = json::parse(b->body);
  EXPECT_EQ(batch["measurements"], 5);
  EXPECT_EQ(batch["state"], "mapped");
  EXPECT_EQ(Status()["aps"], 3);
}

TEST_F(ServerTest, BadRowsAreRejectedByLine) {
  CreateSite("office");
  const std::string body = std::string(kCsvHeader) +
                           "1,00:1a:1e:00:10:01,a,2412,-50,1,2,0.5,,p\n"      // line 2: fine
                           "2,00:1a:1e:00:10,a,2412,-50,1,2,0.5,,p\n"         // 3: short BSSID
                           "3,00:1a:1e:00:10:01,a,2412,10,1,2,0.5,,p\n"       // 4: RSSI >= 0
                           "\n"                                               // 5: blank, skipped
                           "5,00:1a:1e:00:10:01,a,2412,-50,nan,2,0.5,,p\n"    // 6: NaN
                           "6,00:1a:1e:00:10:01,a,2412,-50,1,2,-1,,p\n"       // 7: e < 0
                           "7,00:1a:1e:00:10:01,a,2412,-50,1,2\n"             // 8: short row
                           "8,00:1a:1e:00:10:02,\"b,c\",,-60,1,2,0.5,2,p\n";  // 9: fine
  auto r = PostCsv(alice_, body);
  ASSERT_EQ(r->status, 202) << r->body;
  const json a = json::parse(r->body);
  EXPECT_EQ(a["accepted"], 2);
  EXPECT_EQ(a["rejected"], 5);
  std::vector<int> lines;
  for (const json& e : a["errors"]) {
    lines.push_back(e["line"].get<int>());
    EXPECT_FALSE(e["reason"].get<std::string>().empty());
  }
  EXPECT_EQ(lines, (std::vector<int>{3, 4, 6, 7, 8}));
  // The same rows as JSON; "line" is the row index.
  auto c = Client();
  const json rows = json::array(
      {{{"t_s", 1},
        {"bssid", "00:1a:1e:00:10:01"},
        {"rssi_dbm", -50},
        {"x_m", 1},
        {"y_m", 2},
        {"e_m", 0.5},
        {"floor", 1},
        {"unknown", "ignored"}},
       {{"t_s", 1}, {"bssid", 7}, {"rssi_dbm", -50}, {"x_m", 1}, {"y_m", 2}, {"e_m", 0.5}},
       "not a row"});
  auto j = c.Post("/v1/sites/office/measurements", Auth(alice_), rows.dump(), "application/json");
  ASSERT_EQ(j->status, 202) << j->body;
  const json b = json::parse(j->body);
  EXPECT_EQ(b["accepted"], 1);
  EXPECT_EQ(b["rejected"], 2);
  EXPECT_EQ(b["errors"][0]["line"], 2);
  EXPECT_EQ(b["errors"][1]["line"], 3);
}

// tests/data/server/bad: each file's name starts with the status it must get.
TEST_F(ServerTest, CorpusOfBadBodiesGetsTheDocumentedStatus) {
  CreateSite("office");
  const std::filesystem::path dir = ::apmap::testing::FixturePath("server/bad");
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    std::ifstream in(entry.path(), std::ios::binary);
    std::string body(static_cast<std::size_t>(std::filesystem::file_size(entry.path())), '\0');
    in.read(body.data(), static_cast<std::streamsize>(body.size()));
    const int expected = std::stoi(name.substr(0, 3));
    std::string route = "/v1/sites/office/measurements";
    std::string type = entry.path().extension() == ".csv" ? "text/csv" : "application/json";
    if (name.find("geosubmit") != std::string::npos) route = "/v2/geosubmit";
    if (name.find("geolocate") != std::string::npos) route = "/v1/geolocate";
    const std::string key = route == "/v1/geolocate" ? reader_ : alice_;
    auto c = Client();
    auto r = c.Post(route.c_str(), Auth(key), body, type.c_str());
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, expected) << name << ": " << r->body;
    EXPECT_FALSE(json::parse(r->body, nullptr, false).is_discarded()) << name;
    ++files;
  }
  EXPECT_GE(files, 10);
}

TEST_F(ServerTest, FuzzedBodiesNeverCrashIt) {
  Stop();
  ServerOptions o;
  o.rate_limit = {.rate_per_s = 1e6, .burst = 1e6};  // 150 requests at once
  Start(o);
  CreateSite("office");
  const std::string csv = Csv(FewRows());
  const std::string geo =
      R"({"items":[{"timestamp":1700000000000,"position":{"latitude":55.7105,"longitude":13.21,"accuracy":5},"wifiAccessPoints":[{"macAddress":"00:1a:1e:00:10:01","signalStrength":-60,"ssid":"x"}]}]})";
  std::mt19937 rng(11);  // seeded: the same mutations every run
  auto c = Client();
  for (int i = 0; i < 150; ++i) {
    const bool is_csv = i % 2 == 0;
    std::string body = is_csv ? csv : geo;
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits && !body.empty(); ++e) {
      const std::size_t at = rng() % body.size();
      switch (rng() % 4) {
        case 0:
          body[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          body.erase(at, 1 + rng() % 5);
          break;
        case 2:
          body.insert(at, 1, "\",{}[]:\n\0"[rng() % 9]);
          break;
        default:
          body.resize(at);
      }
    }
    auto r = is_csv ? c.Post("/v1/sites/office/measurements", Auth(alice_), body, "text/csv")
                    : c.Post("/v2/geosubmit", Auth(alice_), body, "application/json");
    ASSERT_TRUE(r) << "request " << i << " got no answer";
    EXPECT_TRUE(r->status == 202 || r->status == 200 || r->status == 400) << r->status << body;
  }
  EXPECT_EQ(c.Get("/healthz")->status, 200);
}

TEST_F(ServerTest, GzipBodyIsInflatedAndTheLimitAppliesAfterwards) {
  Stop();
  ServerOptions o;
  o.max_body_bytes = 64 * 1024;
  Start(o);
  CreateSite("office");
  auto c = Client();
  c.set_compress(true);  // gzip request bodies
  auto ok = c.Post("/v1/sites/office/measurements", Auth(alice_), Csv(FewRows()), "text/csv");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 202) << ok->body;
  // 200 kB of one repeated row compress to a few kB, but inflate beyond the 64 KiB limit.
  std::string big = kCsvHeader;
  while (big.size() < 200'000) big += "1,00:1a:1e:00:10:01,a,2412,-50,1,2,0.5,,p\n";
  auto r = c.Post("/v1/sites/office/measurements", Auth(alice_), big, "text/csv");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  auto plain = Client();
  r = plain.Post("/v1/sites/office/measurements", Auth(alice_), big, "text/csv");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(Status()["measurements"], 5);
}

TEST_F(ServerTest, RateLimitAnswers429WithRetryAfter) {
  Stop();
  ServerOptions o;
  o.rate_limit = {.rate_per_s = 0.5, .burst = 3};
  Start(o);
  auto c = Client();
  int ok = 0, limited = 0;
  std::string retry_after;
  for (int i = 0; i < 6; ++i) {
    auto r = c.Get("/v1/sites/office/status", Auth(reader_));
    ASSERT_TRUE(r);
    if (r->status == 429) {
      ++limited;
      retry_after = r->get_header_value("Retry-After");
    } else {
      ++ok;  // 404: no site, but past the limiter
    }
  }
  EXPECT_EQ(ok, 3);
  EXPECT_EQ(limited, 3);
  EXPECT_EQ(retry_after, "2");  // (1 − 0 tokens) / 0.5 per s
  // Another key has its own bucket.
  EXPECT_NE(c.Get("/v1/sites/office/status", Auth(alice_))->status, 429);
}

// The acceptance check of the jobs: when no job is pending, the served map is `apmap locate`
// (LocateSettings{} = its defaults) on the stored measurements, positions within 1 cm.
TEST_F(ServerTest, ServedMapEqualsLocateOnTheStoredMeasurements) {
  CreateSite("office");
  const locate::Survey survey = locate::SimulateSurvey({});
  // Three phones, several batches each, interleaved.
  const std::vector<std::string> phones = {alice_, bob_,
                                           AddKey("carol", storage::Role::kContributor)};
  const std::size_t per_batch = 400;
  for (std::size_t start = 0, k = 0; start < survey.measurements.size(); start += per_batch, ++k) {
    const std::size_t end = std::min(start + per_batch, survey.measurements.size());
    const std::vector<Measurement> part(survey.measurements.begin() + static_cast<long>(start),
                                        survey.measurements.begin() + static_cast<long>(end));
    auto r = PostCsv(phones[k % phones.size()], Csv(part));
    ASSERT_EQ(r->status, 202) << r->body;
    ASSERT_EQ(json::parse(r->body)["rejected"], 0);
  }
  WaitForMap();
  auto c = Client();
  auto r = c.Get("/v1/sites/office/aps?format=csv", Auth(reader_));
  ASSERT_EQ(r->status, 200);
  std::istringstream csv(r->body);
  const std::vector<formats::ApRecord> served = formats::ReadApEstimates(csv, "aps.csv");
  EXPECT_EQ(r->body.substr(0, r->body.find('\n')), formats::kApEstimateHeader);

  const std::vector<Measurement> stored = store_->SiteMeasurements("office");
  ASSERT_EQ(stored.size(), survey.measurements.size());
  const std::vector<formats::ApRecord> expected =
      formats::ToApRecords(locate::LocateAccessPoints(stored, locate::LocateSettings{}).aps);
  ASSERT_EQ(served.size(), expected.size());
  ASSERT_GE(served.size(), 6u);
  std::map<std::string, formats::ApRecord> by_bssid;
  for (const auto& a : expected) by_bssid[a.bssid] = a;
  for (const formats::ApRecord& a : served) {
    ASSERT_TRUE(by_bssid.count(a.bssid)) << a.bssid;
    const formats::ApRecord& e = by_bssid[a.bssid];
    EXPECT_EQ(a.method, e.method) << a.bssid;
    EXPECT_EQ(a.n_meas, e.n_meas) << a.bssid;
    EXPECT_NEAR(a.x_m, e.x_m, 0.01) << a.bssid;
    EXPECT_NEAR(a.y_m, e.y_m, 0.01) << a.bssid;
  }
  // JSON and GeoJSON forms of the same map.
  auto j = c.Get("/v1/sites/office/aps", Auth(reader_));
  EXPECT_EQ(json::parse(j->body)["aps"].size(), served.size());
  auto g = c.Get("/v1/sites/office/aps?format=geojson", Auth(reader_));
  EXPECT_EQ(json::parse(g->body)["features"].size(), served.size());

  // Erasing one contributor re-estimates without their rows.
  const std::int64_t bob_id = contributor_of_[bob_];
  auto d = c.Delete(("/v1/contributors/" + std::to_string(bob_id)).c_str(), Auth(admin_));
  ASSERT_EQ(d->status, 200) << d->body;
  WaitForMap();
  EXPECT_LT(Status()["measurements"].get<std::size_t>(), survey.measurements.size());
  const std::vector<formats::ApRecord> after =
      formats::ToApRecords(locate::LocateAccessPoints(store_->SiteMeasurements("office"), {}).aps);
  const std::vector<formats::ApRecord> served_after = store_->Map("office");
  ASSERT_EQ(after.size(), served_after.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_NEAR(after[i].x_m, served_after[i].x_m, 0.01);
  }
  auto m = c.Get("/metrics");
  EXPECT_NE(
      m->body.find(
          "apmap_http_requests_total{route=\"POST /v1/sites/{site}/measurements\",code=\"202\"}"),
      std::string::npos);
  EXPECT_NE(m->body.find("apmap_pending_jobs{site=\"office\"} 0"), std::string::npos);
  EXPECT_NE(m->body.find("apmap_aps_outvoted{site=\"office\"} 0"), std::string::npos);
}

// The poisoning guard in the served map: three phones walk the simulated office (its 18 walks
// dealt among them), a fourth submits a survey of its own with every reading 30 m east of
// where it was taken. The worker outvotes the fourth on every AP (contributor_consensus.h):
// the served map is `apmap locate` on the three honest phones' stored rows, every AP flagged
// `outvoted`, and /metrics counts them.
TEST_F(ServerTest, ShiftedContributorIsOutvotedInTheServedMap) {
  CreateSite("office");
  const locate::Survey survey = locate::SimulateSurvey({});
  const std::vector<std::string> phones = {alice_, bob_,
                                           AddKey("carol", storage::Role::kContributor)};
  std::vector<std::vector<Measurement>> walks_of(phones.size());
  int walk = 0;
  for (std::size_t k = 0; k < survey.measurements.size(); ++k) {
    if (k > 0 && survey.measurements[k].t_s - survey.measurements[k - 1].t_s > 60.0) ++walk;
    walks_of[static_cast<std::size_t>(walk) % phones.size()].push_back(survey.measurements[k]);
  }
  for (std::size_t p = 0; p < phones.size(); ++p) {
    ASSERT_EQ(PostCsv(phones[p], Csv(walks_of[p]))->status, 202);
  }
  const std::string mallory = AddKey("mallory", storage::Role::kContributor);
  std::vector<Measurement> shifted = locate::SimulateSurvey({.seed = 7}).measurements;
  for (Measurement& m : shifted) m.x_m += 30.0;
  ASSERT_EQ(PostCsv(mallory, Csv(shifted))->status, 202);
  WaitForMap();

  const storage::SiteRows stored = store_->SiteMeasurementRows("office");
  std::vector<Measurement> honest;
  for (std::size_t k = 0; k < stored.measurements.size(); ++k) {
    if (stored.contributor_ids[k] != contributor_of_[mallory]) {
      honest.push_back(stored.measurements[k]);
    }
  }
  ASSERT_EQ(honest.size(), survey.measurements.size());
  const std::vector<formats::ApRecord> expected =
      formats::ToApRecords(locate::LocateAccessPoints(honest, locate::LocateSettings{}).aps);
  const std::vector<formats::ApRecord> served = store_->Map("office");
  ASSERT_EQ(served.size(), expected.size());
  ASSERT_EQ(served.size(), survey.aps.size());
  for (std::size_t i = 0; i < served.size(); ++i) {
    EXPECT_EQ(served[i].bssid, expected[i].bssid);
    EXPECT_NEAR(served[i].x_m, expected[i].x_m, 0.01) << served[i].bssid;
    EXPECT_NEAR(served[i].y_m, expected[i].y_m, 0.01) << served[i].bssid;
    EXPECT_EQ(served[i].n_meas, expected[i].n_meas) << served[i].bssid;
    EXPECT_NE(served[i].flags.find("outvoted"), std::string::npos) << served[i].bssid;
    EXPECT_NE(served[i].note.find("left out"), std::string::npos) << served[i].bssid;
  }
  auto m = Client().Get("/metrics");
  EXPECT_NE(m->body.find("apmap_aps_outvoted{site=\"office\"} 6"), std::string::npos) << m->body;
}

// geosubmit (WGS84 reports) → the map → geolocate, on a rotated site.
TEST_F(ServerTest, GeosubmitThenGeolocateRoundTrip) {
  const double rotation_deg = 30.0;
  CreateSite("office", 55.7105, 13.2100, rotation_deg);
  const storage::Site site = *store_->FindSite("office");
  const locate::Survey survey = locate::SimulateSurvey({});
  // One report per scan (consecutive rows of one time and position): the dead-reckoned
  // local position as the report's WGS84 position.
  std::vector<std::vector<const Measurement*>> scans;
  for (const Measurement& m : survey.measurements) {
    if (scans.empty() || scans.back()[0]->t_s != m.t_s || scans.back()[0]->x_m != m.x_m ||
        scans.back()[0]->y_m != m.y_m) {
      scans.emplace_back();
    }
    scans.back().push_back(&m);
  }
  json items = json::array();
  for (const auto& rows : scans) {
    double lat = 0, lon = 0;
    ToWgs84(site, {rows[0]->x_m, rows[0]->y_m}, lat, lon);
    json aps = json::array();
    for (const Measurement* m : rows) {
      aps.push_back({{"macAddress", m->bssid},
                     {"signalStrength", m->rssi_dbm},
                     {"frequency", m->freq_mhz},
                     {"radioType", "802.11n"}});
    }
    aps.push_back({{"macAddress", "02:00:00:00:00:99"},
                   {"signalStrength", -40},
                   {"ssid", "phone_nomap"}});  // opted out: dropped
    items.push_back(
        {{"timestamp", rows[0]->t_s * 1000.0},
         {"position",
          {{"latitude", lat}, {"longitude", lon}, {"accuracy", rows[0]->e_m}, {"source", "fused"}}},
         {"wifiAccessPoints", aps},
         {"cellTowers", json::array()}});
  }
  auto c = Client();
  const json body = {{"items", items}};
  auto r = c.Post(("/v2/geosubmit?key=" + alice_).c_str(), body.dump(), "application/json");
  ASSERT_EQ(r->status, 200) << r->body;
  const json answer = json::parse(r->body);
  EXPECT_EQ(answer["accepted"], survey.measurements.size());
  EXPECT_EQ(answer["rejected"], scans.size());  // the _nomap APs
  WaitForMap();
  // WGS84 → local with the rotation gives back the local positions (1 mm), in order.
  const std::vector<Measurement> stored = store_->SiteMeasurements("office");
  ASSERT_EQ(stored.size(), survey.measurements.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    ASSERT_EQ(stored[i].bssid, survey.measurements[i].bssid);
    ASSERT_NEAR(stored[i].x_m, survey.measurements[i].x_m, 1e-3);
    ASSERT_NEAR(stored[i].y_m, survey.measurements[i].y_m, 1e-3);
  }
  // Geolocate a scan taken in the middle of the survey.
  auto it = scans.begin() + static_cast<long>(scans.size() / 2);
  while (it->size() < 3) ++it;
  json wifi = json::array();
  for (const Measurement* m : (*it)) {
    wifi.push_back(
        {{"macAddress", m->bssid}, {"signalStrength", m->rssi_dbm}, {"frequency", m->freq_mhz}});
  }
  auto g =
      c.Post(("/v1/geolocate?key=" + reader_).c_str(),
             json({{"considerIp", false}, {"wifiAccessPoints", wifi}}).dump(), "application/json");
  ASSERT_EQ(g->status, 200) << g->body;
  const json fix = json::parse(g->body);
  const LocalPoint p = ToLocal(site, fix["location"]["lat"], fix["location"]["lng"]);
  const double error_m = std::hypot(p.x_m - (*it)[0]->x_m, p.y_m - (*it)[0]->y_m);
  EXPECT_LT(error_m, 15.0);
  EXPECT_GT(fix["accuracy"].get<double>(), 0.0);

  // One known AP plus a made-up one reveals nothing: ichnaea's 404 body.
  const json lone = {{"wifiAccessPoints",
                      {{{"macAddress", (*it)[0]->bssid}, {"signalStrength", -50}},
                       {{"macAddress", "02:11:22:33:44:55"}, {"signalStrength", -50}}}}};
  auto n = c.Post(("/v1/geolocate?key=" + reader_).c_str(), lone.dump(), "application/json");
  ASSERT_EQ(n->status, 404);
  const json nf = json::parse(n->body);
  EXPECT_EQ(nf["error"]["errors"][0]["reason"], "notFound");
  EXPECT_EQ(nf["error"]["errors"][0]["domain"], "geolocation");
  EXPECT_EQ(nf["error"]["code"], 404);
  EXPECT_EQ(nf["error"]["message"], "Not found");

  // A report far from every site is refused with a reason.
  const json far = {
      {"items",
       {{{"position", {{"latitude", 10.0}, {"longitude", 10.0}}},
         {"wifiAccessPoints", {{{"macAddress", "00:11:22:33:44:55"}, {"signalStrength", -50}}}}}}}};
  auto f = c.Post(("/v2/geosubmit?key=" + alice_).c_str(), far.dump(), "application/json");
  ASSERT_EQ(f->status, 400);
  EXPECT_EQ(json::parse(f->body)["error"]["errors"][0]["reason"], "outsideSites");
  // A field of the wrong type: 400 with its path.
  const json bad = {{"items",
                     {{{"position", {{"latitude", 55.71}, {"longitude", 13.21}}}},
                      {{"position", {{"latitude", "north"}, {"longitude", 13.21}}}}}}};
  auto b = c.Post(("/v2/geosubmit?key=" + alice_).c_str(), bad.dump(), "application/json");
  ASSERT_EQ(b->status, 400);
  const json e = json::parse(b->body);
  EXPECT_EQ(e["error"]["errors"][0]["reason"], "parseError");
  EXPECT_EQ(e["error"]["errors"][0]["location"], "items[1].position.latitude");
  EXPECT_EQ(e["error"]["code"], 400);
}

// Readings of one AP along a corridor from (x0_m, 0), RSSI from a log-distance model around
// (ap_x_m, ap_y_m); four phones (devices) take turns.
std::vector<Measurement> Corridor(const std::string& bssid, double ap_x_m, double ap_y_m,
                                  double x0_m, double t0_s = 100.0) {
  std::vector<Measurement> rows;
  for (int i = 0; i < 20; ++i) {
    Measurement m;
    m.t_s = t0_s + i;
    m.bssid = bssid;
    m.x_m = x0_m + 0.5 * i;
    m.y_m = 0.3 * i;
    m.rssi_dbm = -40.0 - 30.0 * std::log10(1.0 + std::hypot(m.x_m - ap_x_m, m.y_m - ap_y_m));
    m.e_m = 0.5;
    m.device = std::array<const char*, 4>{"p0", "p1", "p2", "p3"}[static_cast<std::size_t>(i % 4)];
    rows.push_back(m);
  }
  return rows;
}

void Append(std::vector<Measurement>& to, const std::vector<Measurement>& rows) {
  to.insert(to.end(), rows.begin(), rows.end());
}

// An AP heard 1 km apart is blocked as moved (ichnaea's rule, locate/moved_ap.h): in the served
// map without a position, flagged `moved`, counted in /metrics, and not used for positioning:
// one real AP plus the moved one is below the two known APs geolocate needs.
TEST_F(ServerTest, MovedApIsFlaggedAndBlocked) {
  CreateSite("office");
  std::vector<Measurement> rows;
  Append(rows, Corridor("00:1a:1e:00:20:01", 2.0, 3.0, 0.0));
  Append(rows, Corridor("00:1a:1e:00:20:02", 8.0, 1.0, 0.0));
  Append(rows, Corridor("00:1a:1e:00:20:03", 5.0, 5.0, 0.0));
  Append(rows, Corridor("00:1a:1e:00:20:03", 1005.0, 5.0, 1000.0));  // the same BSSID 1 km away
  ASSERT_EQ(PostCsv(alice_, Csv(rows))->status, 202);
  WaitForMap();
  bool flagged = false;
  for (const formats::ApRecord& r : store_->Map("office")) {
    if (r.bssid != "00:1a:1e:00:20:03") continue;
    flagged = r.flags.find("moved") != std::string::npos;
    EXPECT_FALSE(r.has_position());
    EXPECT_NE(r.note.find("blocked until"), std::string::npos) << r.note;
  }
  EXPECT_TRUE(flagged);
  const std::vector<locate::ApBlock> blocks = store_->ApBlocks("office");
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].bssid, "00:1a:1e:00:20:03");
  EXPECT_EQ(blocks[0].block_count, 1);
  auto c = Client();
  const auto query = [&](const char* a, const char* b) {
    const json q = {{"wifiAccessPoints",
                     {{{"macAddress", a}, {"signalStrength", -55}},
                      {{"macAddress", b}, {"signalStrength", -60}}}}};
    return c.Post(("/v1/geolocate?key=" + reader_).c_str(), q.dump(), "application/json")->status;
  };
  EXPECT_EQ(query("00:1a:1e:00:20:01", "00:1a:1e:00:20:02"), 200);
  EXPECT_EQ(query("00:1a:1e:00:20:01", "00:1a:1e:00:20:03"), 404);
  auto m = c.Get("/metrics");
  EXPECT_NE(m->body.find("apmap_aps_moved{site=\"office\"} 1"), std::string::npos) << m->body;
}

// The block's life cycle through the worker and the store, on the worker's clock: a fixed AP,
// then heard 400 m away (blocked, its old readings forgotten), readings during the 48 h
// forgotten too, then re-admitted at its new place from the readings after the block.
TEST(MovedApWorker, BlockedFor48HoursThenLearntAtItsNewPlace) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("apmap_moved_worker_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    auto store = storage::OpenSqliteStore(dir / "apmap.db");
    store->CreateSite({.id = "office"});
    const auto key =
        store->AddKey(storage::Sha256Hex("k"), "phone", storage::Role::kContributor, 0);
    double now_s = 1.7e9;
    const auto submit = [&](const std::vector<Measurement>& rows) {
      storage::NewBatch b;
      b.site_id = "office";
      b.contributor_id = key.contributor_id;
      b.body_sha256 = storage::Sha256Hex(std::to_string(now_s));
      b.accepted = rows;
      b.errors_json = "[]";
      b.now_s = now_s;
      store->AddBatch(b);
    };
    MapWorker worker(*store, {.owner = "w", .locate_threads = 1, .clock = [&] { return now_s; }});
    const std::string ap = "00:1a:1e:00:20:03";
    const auto row_of = [&]() {
      for (const formats::ApRecord& r : store->Map("office")) {
        if (r.bssid == ap) return r;
      }
      ADD_FAILURE() << "no row for " << ap;
      return formats::ApRecord{};
    };
    submit(Corridor(ap, 5.0, 5.0, 0.0));
    ASSERT_EQ(worker.RunOnce(), 1u);
    EXPECT_TRUE(row_of().has_position());
    EXPECT_LT(row_of().x_m, 20.0);
    now_s += 86400.0;
    submit(Corridor(ap, 405.0, 5.0, 400.0));  // moved 400 m
    ASSERT_EQ(worker.RunOnce(), 1u);
    EXPECT_NE(row_of().flags.find("moved"), std::string::npos);
    EXPECT_FALSE(row_of().has_position());
    ASSERT_EQ(store->ApBlocks("office").size(), 1u);
    EXPECT_EQ(store->ApBlocks("office")[0].block_last_s, now_s);
    now_s += 3600.0;
    submit(Corridor(ap, 405.0, 5.0, 400.0));  // during the block: forgotten
    ASSERT_EQ(worker.RunOnce(), 1u);
    EXPECT_FALSE(row_of().has_position());
    now_s += 48 * 3600.0;
    submit(Corridor(ap, 405.0, 5.0, 400.0));  // after it: the AP at its new place
    ASSERT_EQ(worker.RunOnce(), 1u);
    const formats::ApRecord after = row_of();
    ASSERT_TRUE(after.has_position());
    EXPECT_EQ(after.flags.find("moved"), std::string::npos) << after.flags;
    EXPECT_NEAR(after.x_m, 405.0, 10.0);
    EXPECT_EQ(after.n_meas, 20u);  // only the readings after the block
    EXPECT_EQ(store->ApBlocks("office")[0].block_count, 1);
  }
  std::filesystem::remove_all(dir);
}

// The web map's hook: --web-root is served under /map/ (nothing else from disk).
TEST_F(ServerTest, WebRootIsServedUnderMap) {
  const std::filesystem::path web = std::filesystem::temp_directory_path() /
                                    ("apmap_server_test_web_" + std::to_string(getpid()));
  std::filesystem::create_directories(web);
  std::ofstream(web / "index.html") << "<html>apmap map</html>\n";
  Stop();
  ServerOptions o;
  o.web_map.web_root = web.string();  // the web map's options (static_files.h)
  Start(o);
  auto c = Client();
  auto r = c.Get("/map/index.html");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, "<html>apmap map</html>\n");
  EXPECT_EQ(c.Get("/map/../apmap.db")->status, 404);
  std::filesystem::remove_all(web);
}

}  // namespace
}  // namespace apmap::server
