// The web map's static routes (server/static_files.h): path resolution refuses traversal,
// hidden names and symlinks out of the root; over HTTP the page, Leaflet and floor files come
// with their types, ETags (304 on If-None-Match) and cache policy; /map redirects to /map/.
#include "apmap/server/static_files.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace apmap::server {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apmap_static_files_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    Write(dir_ / "web/index.html", "<!doctype html><title>map</title>");
    Write(dir_ / "web/map.js", "'use strict';");
    Write(dir_ / "web/sub/a.CSS", "body {}");
    Write(dir_ / "web/.hidden", "secret");
    Write(dir_ / "leaflet/leaflet.js", "var L = {};");
    Write(dir_ / "leaflet/images/layers.png", std::string("\x89PNG\r\n", 6));
    Write(dir_ / "floors/office/floors.json", R"({"floors": []})");
    Write(dir_ / "secret.txt", "outside the roots");
    fs::create_symlink(dir_ / "secret.txt", dir_ / "web/escape.txt");
    fs::create_symlink(dir_ / "web/map.js", dir_ / "web/inside.js");
  }
  void TearDown() override {
    if (http_) http_->stop();
    if (thread_.joinable()) thread_.join();
    fs::remove_all(dir_);
  }

  httplib::Client Serve(const StaticFilesOptions& o) {
    http_ = std::make_unique<httplib::Server>();
    RegisterStaticFiles(*http_, o, [](const std::string&, StaticHandler h) { return h; });
    const int port = http_->bind_to_any_port("127.0.0.1");
    EXPECT_GT(port, 0);
    thread_ = std::thread([this] { http_->listen_after_bind(); });
    httplib::Client c("127.0.0.1", port);
    for (int i = 0; i < 200 && !http_->is_running(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return c;
  }
  StaticFilesOptions All() const {
    return {(dir_ / "web").string(), (dir_ / "leaflet").string(), (dir_ / "floors").string()};
  }

  fs::path dir_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
};

TEST_F(StaticFilesTest, ResolveUnderAcceptsPlainNamesInsideTheRoot) {
  const std::string root = (dir_ / "web").string();
  EXPECT_EQ(ResolveUnder(root, "map.js"), fs::canonical(dir_ / "web/map.js").string());
  EXPECT_EQ(ResolveUnder(root, "sub/a.CSS"), fs::canonical(dir_ / "web/sub/a.CSS").string());
  // A symlink that stays inside the root is followed.
  EXPECT_EQ(ResolveUnder(root, "inside.js"), fs::canonical(dir_ / "web/map.js").string());
}

TEST_F(StaticFilesTest, ResolveUnderRefusesTraversalHiddenNamesAndEscapingSymlinks) {
  const std::string root = (dir_ / "web").string();
  for (const char* bad :
       {"../secret.txt", "sub/../../secret.txt", "sub/../map.js", "./map.js", ".hidden", "",
        "/etc/passwd", "sub//a.CSS", "sub\\a.CSS", "sub", "escape.txt", "missing.js", "map.js/"}) {
    EXPECT_FALSE(ResolveUnder(root, bad).has_value()) << bad;
  }
  EXPECT_FALSE(ResolveUnder("", "map.js").has_value());
  EXPECT_FALSE(ResolveUnder((dir_ / "nowhere").string(), "map.js").has_value());
  EXPECT_FALSE(ResolveUnder(root, std::string("map.js\0x", 8)).has_value());
}

TEST_F(StaticFilesTest, ContentTypes) {
  EXPECT_EQ(ContentTypeFor("a/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(ContentTypeFor("map.JS"), "text/javascript; charset=utf-8");
  EXPECT_EQ(ContentTypeFor("x.css"), "text/css; charset=utf-8");
  EXPECT_EQ(ContentTypeFor("floor0.svg"), "image/svg+xml");
  EXPECT_EQ(ContentTypeFor("plan.jpeg"), "image/jpeg");
  EXPECT_EQ(ContentTypeFor("floors.json"), "application/json");
  EXPECT_EQ(ContentTypeFor("README"), "application/octet-stream");
}

TEST_F(StaticFilesTest, ServesThePageLeafletAndFloorsWithCacheHeaders) {
  httplib::Client c = Serve(All());
  auto page = c.Get("/map/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, "<!doctype html><title>map</title>");
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(page->get_header_value("Cache-Control"), "no-cache");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  const std::string etag = page->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto again = c.Get("/map/", {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  EXPECT_TRUE(again->body.empty());

  auto leaflet = c.Get("/map/leaflet/leaflet.js");
  ASSERT_TRUE(leaflet);
  EXPECT_EQ(leaflet->status, 200);
  EXPECT_EQ(leaflet->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(leaflet->get_header_value("Cache-Control"), "public, max-age=86400");
  auto png = c.Get("/map/leaflet/images/layers.png");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.size(), 6u);
  auto floors = c.Get("/map/sites/office/floors.json");
  ASSERT_TRUE(floors);
  EXPECT_EQ(floors->status, 200);
  EXPECT_EQ(floors->get_header_value("Content-Type"), "application/json");
  auto script = c.Get("/map/map.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->get_header_value("X-Content-Type-Options"), "nosniff");

  auto bare = c.Get("/map");
  ASSERT_TRUE(bare);
  EXPECT_EQ(bare->status, 301);
  EXPECT_EQ(bare->get_header_value("Location"), "/map/");
}

TEST_F(StaticFilesTest, RefusedPathsAre404) {
  httplib::Client c = Serve(All());
  for (const char* bad :
       {"/map/../secret.txt", "/map/%2e%2e/secret.txt", "/map/sub/%2e%2e/%2e%2e/secret.txt",
        "/map/leaflet/..%2f..%2fsecret.txt", "/map/.hidden", "/map/escape.txt",
        "/map/sites/../web/index.html", "/map/missing.js", "/map/sub"}) {
    auto res = c.Get(bad);
    ASSERT_TRUE(res) << bad;
    EXPECT_EQ(res->status, 404) << bad;
    EXPECT_EQ(res->body.find("outside the roots"), std::string::npos) << bad;
  }
}

TEST_F(StaticFilesTest, MissingFoldersAre404NotErrors) {
  httplib::Client c = Serve({(dir_ / "none").string(), "", ""});
  for (const char* path :
       {"/map/", "/map/map.js", "/map/leaflet/leaflet.js", "/map/sites/office/floors.json"}) {
    auto res = c.Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 404) << path;
  }
}

}  // namespace
}  // namespace apmap::server
