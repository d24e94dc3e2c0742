#include "apmap/server/server.h"

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "apmap/formats/api/ichnaea.h"
#include "apmap/formats/api/measurement_rows.h"
#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/aps/ap_geojson.h"
#include "apmap/formats/aps/ap_map_file.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/position/scan_locator.h"
#include "apmap/server/metrics.h"
#include "apmap/server/site_frame.h"
#include "apmap/storage/key_hash.h"

// Last: <httplib.h> pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace apmap::server {
namespace {

using httplib::ContentReader;
using httplib::Request;
using httplib::Response;
using nlohmann::json;
using storage::Role;

constexpr const char* kSite = "([A-Za-z0-9_.-]{1,64})";

// What the logger needs of the request being served (set by the pre-routing handler and the
// route's wrapper on the thread that serves it; httplib serves one request per thread at a
// time, logger included).
thread_local std::chrono::steady_clock::time_point t_start;
thread_local std::string t_route;

void SendJson(Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void SendError(Response& res, int status, const std::string& message) {
  SendJson(res, status, {{"error", formats::EscapeForMessage(message)}});
}

// The answer when a scan reveals nothing: fewer than two distinct physical APs of the map heard
// (so that one real AP and a made-up one cannot be used to look an AP up).
constexpr std::size_t kMinKnownSites = 2;

// 1 to 64 characters of [A-Za-z0-9_.-] (the route pattern kSite). Not std::regex: GCC 12 warns
// (maybe-uninitialized, a false positive) inside <regex> in the sanitizer build.
bool ValidSiteId(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (const char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Whether the '|'-separated flag names (locate/hygiene.h) hold name.
bool HasFlag(std::string_view flags, std::string_view name) {
  while (!flags.empty()) {
    const std::size_t bar = flags.find('|');
    if (flags.substr(0, bar) == name) return true;
    if (bar == std::string_view::npos) break;
    flags.remove_prefix(bar + 1);
  }
  return false;
}

// Blocked from positioning: moved (moved_ap.h; such a row has no position anyway) or spread
// (locate's own flag for readings too far apart, which the moved rule leaves none of).
bool IsMoved(std::string_view flags) { return HasFlag(flags, "moved") || HasFlag(flags, "spread"); }

json SiteJson(const storage::Site& site) {
  return {{"id", site.id},
          {"origin",
           {{"lat", site.origin_lat_deg},
            {"lon", site.origin_lon_deg},
            {"height_m", site.origin_height_m}}},
          {"rotation_deg", site.rotation_deg},
          {"extent_m", site.extent_m}};
}

// A key as the admin routes show it: never the key, nor its hash.
json KeyJson(const storage::KeyInfo& k) {
  return {
      {"id", k.key_id},           {"contributor", k.contributor_id},
      {"name", k.name},           {"role", storage::RoleName(k.role)},
      {"created_s", k.created_s}, {"revoked_s", k.revoked() ? json(k.revoked_s) : json(nullptr)}};
}

position::Scan ToScan(const std::vector<formats::IchnaeaWifi>& wifi) {
  position::Scan scan;
  for (const formats::IchnaeaWifi& w : wifi) {
    WifiObservation& o = scan.observations.emplace_back();
    o.bssid = w.bssid;
    o.ssid = w.ssid;
    o.rssi_dbm = w.rssi_dbm;
    o.freq_mhz = w.freq_mhz;
    o.age_s = w.age_s;
  }
  return scan;
}

}  // namespace

struct Server::Impl {
  Impl(storage::Store& s, ServerOptions opts)
      : store(s),
        o(std::move(opts)),
        limiter(o.rate_limit),
        worker(s, o.worker, [this](const std::string& site) { DropMap(site); }) {
    if (o.threads < 1 || o.max_body_bytes < 1 || o.keep_alive_max_count < 1 ||
        o.keep_alive_timeout_s < 0 || o.read_timeout_s < 1 || o.write_timeout_s < 1 || o.port < 0 ||
        o.port > 65535 || !(o.default_accuracy_m > 0.0)) {
      throw std::invalid_argument(
          "server options: threads, max_body_bytes, keep_alive_max_count >= 1, timeouts >= 1 s, "
          "port in [0, 65535], default_accuracy_m > 0 required");
    }
    Routes();
  }

  storage::Store& store;
  ServerOptions o;
  httplib::Server http;
  RateLimiter limiter;
  Metrics metrics;
  MapWorker worker;
  bool worker_started = false;
  std::mutex cache_mutex;
  std::map<std::string, std::shared_ptr<const position::ApMap>> maps;

  void DropMap(const std::string& site) {
    std::lock_guard lock(cache_mutex);
    maps.erase(site);
  }

  // The site's AP map for positioning, built once per published map.
  std::shared_ptr<const position::ApMap> MapOf(const std::string& site) {
    {
      std::lock_guard lock(cache_mutex);
      if (auto it = maps.find(site); it != maps.end()) return it->second;
    }
    // Moved APs are blocked (ichnaea's rule, locate/moved_ap.h): an AP flagged `moved` was
    // heard at places further apart than one fixed transmitter reaches, so it stays in the
    // served map with its flag but is not used to position anyone.
    std::vector<formats::ApRecord> records = store.Map(site);
    std::erase_if(records, [](const formats::ApRecord& r) { return IsMoved(r.flags); });
    auto map = std::make_shared<const position::ApMap>(formats::ApMapRows(records));
    std::lock_guard lock(cache_mutex);
    maps[site] = map;
    return map;
  }

  // --- authentication, roles, rate limit ------------------------------------------------------
  std::optional<storage::KeyInfo> Authenticate(const Request& req, Response& res,
                                               std::initializer_list<Role> roles,
                                               bool ichnaea = false) {
    std::string key;
    const std::string auth = req.get_header_value("Authorization");
    if (auth.rfind("Bearer ", 0) == 0) {
      key = auth.substr(7);
    } else if (req.has_param("key")) {
      key = req.get_param_value("key");
    }
    const auto fail = [&](int status, const char* reason, const std::string& message) {
      if (ichnaea) {
        SendJson(res, status, formats::IchnaeaErrorBody(status, "usageLimits", reason, message));
      } else {
        SendError(res, status, message);
      }
    };
    if (key.empty()) {
      res.set_header("WWW-Authenticate", "Bearer");
      fail(401, "keyInvalid", "missing API key (Authorization: Bearer KEY or ?key=KEY)");
      return std::nullopt;
    }
    std::optional<storage::KeyInfo> info = store.FindKey(storage::Sha256Hex(key));
    if (!info || info->revoked()) {
      res.set_header("WWW-Authenticate", "Bearer");
      fail(401, "keyInvalid", info ? "revoked API key" : "unknown API key");
      return std::nullopt;
    }
    bool allowed = info->role == Role::kAdmin;
    for (Role r : roles) allowed = allowed || r == info->role;
    if (!allowed) {
      fail(403, "forbidden",
           "the key's role " + std::string(storage::RoleName(info->role)) +
               " may not use this route");
      return std::nullopt;
    }
    if (const int wait_s = limiter.Acquire(info->key_id, std::chrono::steady_clock::now());
        wait_s > 0) {
      res.set_header("Retry-After", std::to_string(wait_s));
      fail(429, "rateLimitExceeded",
           "rate limit exceeded; retry after " + std::to_string(wait_s) + " s");
      return std::nullopt;
    }
    return info;
  }

  // Reads the (inflated) body into out; false with the response set when it is too large or
  // cannot be read.
  bool ReadBody(const Request& req, Response& res, const ContentReader& reader, std::string& out,
                bool ichnaea = false) {
    bool too_large = false;
    const std::size_t limit = o.max_body_bytes;
    const bool ok = reader([&](const char* data, std::size_t n) {
      if (out.size() + n > limit) {
        too_large = true;
        return false;
      }
      out.append(data, n);
      return true;
    });
    if (ok) return true;
    if (too_large || req.get_header_value<std::uint64_t>("Content-Length") > limit) {
      const std::string message =
          "request body larger than " + std::to_string(limit) + " bytes (after inflation)";
      if (ichnaea) {
        SendJson(res, 413, formats::IchnaeaErrorBody(413, "global", "payloadTooLarge", message));
      } else {
        SendError(res, 413, message);
      }
    } else {
      SendError(res, 400, "the request body could not be read (truncated or bad gzip?)");
    }
    return false;
  }

  // --- route wrappers: route label for the metrics, exceptions → 500 --------------------------
  httplib::Server::Handler Wrap(std::string route,
                                std::function<void(const Request&, Response&)> f) {
    return [route = std::move(route), f = std::move(f)](const Request& req, Response& res) {
      t_route = route;
      try {
        f(req, res);
      } catch (const std::exception& e) {
        SendError(res, 500, std::string("internal error: ") + e.what());
      }
    };
  }

  httplib::Server::HandlerWithContentReader WrapBody(
      std::string route,
      std::function<void(const Request&, Response&, const ContentReader&, bool&)> f) {
    return [this, route = std::move(route), f = std::move(f)](const Request& req, Response& res,
                                                              const ContentReader& reader) {
      t_route = route;
      bool consumed = false;
      try {
        f(req, res, reader, consumed);
      } catch (const std::exception& e) {
        SendError(res, 500, std::string("internal error: ") + e.what());
      }
      if (!consumed) {
        // Drain what the client sent (bounded), so that a keep-alive connection stays in step.
        std::size_t seen = 0;
        reader([&](const char*, std::size_t n) {
          seen += n;
          return seen <= o.max_body_bytes;
        });
      }
    };
  }

  void Routes();
  void PostSites(const Request& req, Response& res, const ContentReader& reader, bool& consumed);
  void GetSites(const Request& req, Response& res);
  void GetKeys(const Request& req, Response& res);
  void DeleteKey(const Request& req, Response& res);
  void PostMeasurements(const Request& req, Response& res, const ContentReader& reader,
                        bool& consumed);
  void GetMeasurements(const Request& req, Response& res);
  void GetBatch(const Request& req, Response& res);
  void GetStatus(const Request& req, Response& res);
  void GetAps(const Request& req, Response& res);
  void PostLocate(const Request& req, Response& res, const ContentReader& reader, bool& consumed);
  void DeleteContributor(const Request& req, Response& res);
  void PostGeosubmit(const Request& req, Response& res, const ContentReader& reader,
                     bool& consumed);
  void PostGeolocate(const Request& req, Response& res, const ContentReader& reader,
                     bool& consumed);
  void GetMetrics(const Request& req, Response& res);

  std::optional<storage::Site> SiteOrNotFound(const Request& req, Response& res) {
    std::optional<storage::Site> site = store.FindSite(req.matches[1].str());
    if (!site) SendError(res, 404, "no site " + req.matches[1].str());
    return site;
  }
};

void Server::Impl::Routes() {
  const std::string site = std::string("/v1/sites/") + kSite;
  using std::placeholders::_1, std::placeholders::_2, std::placeholders::_3, std::placeholders::_4;
  http.Post("/v1/sites",
            WrapBody("POST /v1/sites", std::bind(&Impl::PostSites, this, _1, _2, _3, _4)));
  http.Get("/v1/sites", Wrap("GET /v1/sites", std::bind(&Impl::GetSites, this, _1, _2)));
  http.Get("/v1/keys", Wrap("GET /v1/keys", std::bind(&Impl::GetKeys, this, _1, _2)));
  http.Delete("/v1/keys/([0-9]{1,18})",
              Wrap("DELETE /v1/keys/{id}", std::bind(&Impl::DeleteKey, this, _1, _2)));
  http.Post(site + "/measurements",
            WrapBody("POST /v1/sites/{site}/measurements",
                     std::bind(&Impl::PostMeasurements, this, _1, _2, _3, _4)));
  http.Get(site + "/measurements", Wrap("GET /v1/sites/{site}/measurements",
                                        std::bind(&Impl::GetMeasurements, this, _1, _2)));
  http.Get(site + "/batches/([0-9]{1,18})",
           Wrap("GET /v1/sites/{site}/batches/{batch}", std::bind(&Impl::GetBatch, this, _1, _2)));
  http.Get(site + "/status",
           Wrap("GET /v1/sites/{site}/status", std::bind(&Impl::GetStatus, this, _1, _2)));
  http.Get(site + "/aps", Wrap("GET /v1/sites/{site}/aps", std::bind(&Impl::GetAps, this, _1, _2)));
  http.Post(site + "/locate", WrapBody("POST /v1/sites/{site}/locate",
                                       std::bind(&Impl::PostLocate, this, _1, _2, _3, _4)));
  http.Delete(
      "/v1/contributors/([0-9]{1,18})",
      Wrap("DELETE /v1/contributors/{id}", std::bind(&Impl::DeleteContributor, this, _1, _2)));
  http.Post("/v2/geosubmit",
            WrapBody("POST /v2/geosubmit", std::bind(&Impl::PostGeosubmit, this, _1, _2, _3, _4)));
  http.Post("/v1/geolocate",
            WrapBody("POST /v1/geolocate", std::bind(&Impl::PostGeolocate, this, _1, _2, _3, _4)));
  http.Get("/healthz", Wrap("GET /healthz", [this](const Request&, Response& res) {
             (void)store.Sites();  // the store answers
             res.set_content("ok\n", "text/plain");
           }));
  http.Get("/metrics", Wrap("GET /metrics", std::bind(&Impl::GetMetrics, this, _1, _2)));
  RegisterStaticFiles(http, o.web_map, [this](const std::string& route, StaticHandler f) {
    return StaticHandler(Wrap(route, std::move(f)));
  });

  http.set_pre_routing_handler([](const Request&, Response&) {
    t_start = std::chrono::steady_clock::now();
    t_route = "unmatched";
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_logger([this](const Request&, const Response& res) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    metrics.Request(t_route, res.status, s);
  });
  http.set_error_handler(httplib::Server::HandlerWithResponse([](const Request&, Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    SendError(res, res.status, res.status == 404 ? "no such route" : "request refused");
    return httplib::Server::HandlerResponse::Handled;
  }));
  http.set_exception_handler([](const Request&, Response& res, const std::exception_ptr&) {
    SendError(res, 500, "internal error");
  });
  const int threads = o.threads;
  http.new_task_queue = [threads] {
    return new httplib::ThreadPool(static_cast<std::size_t>(threads));
  };
  http.set_payload_max_length(o.max_body_bytes);
  http.set_keep_alive_max_count(static_cast<std::size_t>(o.keep_alive_max_count));
  http.set_keep_alive_timeout(o.keep_alive_timeout_s);
  http.set_read_timeout(o.read_timeout_s);
  http.set_write_timeout(o.write_timeout_s);
}

void Server::Impl::PostSites(const Request& req, Response& res, const ContentReader& reader,
                             bool& consumed) {
  if (!Authenticate(req, res, {Role::kAdmin})) return;
  std::string body;
  consumed = true;
  if (!ReadBody(req, res, reader, body)) return;
  const json doc = json::parse(body, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    return SendError(res, 400, "body: expected a JSON object");
  }
  storage::Site site;
  const auto number = [&](const json& obj, const char* key, double& out, bool required) {
    const auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) return !required;
    if (!it->is_number()) return false;
    out = it->get<double>();
    return std::isfinite(out);
  };
  const auto id = doc.find("id");
  if (id == doc.end() || !id->is_string() || !ValidSiteId(id->get<std::string>())) {
    return SendError(res, 400, "id: 1 to 64 characters of A-Z a-z 0-9 _ . - required");
  }
  site.id = id->get<std::string>();
  const auto origin = doc.find("origin");
  if (origin == doc.end() || !origin->is_object() ||
      !number(*origin, "lat", site.origin_lat_deg, true) ||
      !number(*origin, "lon", site.origin_lon_deg, true) || std::abs(site.origin_lat_deg) > 90.0 ||
      std::abs(site.origin_lon_deg) > 180.0) {
    return SendError(res, 400, "origin: {\"lat\": [-90, 90], \"lon\": [-180, 180]} required");
  }
  if (!number(*origin, "height_m", site.origin_height_m, false)) {
    return SendError(res, 400, "origin.height_m: not a number");
  }
  if (!number(doc, "rotation_deg", site.rotation_deg, false) ||
      !(std::abs(site.rotation_deg) < 360.0)) {
    return SendError(res, 400, "rotation_deg: a number in (-360, 360) required");
  }
  if (!number(doc, "extent_m", site.extent_m, false) || !(site.extent_m > 0.0)) {
    return SendError(res, 400, "extent_m: a number > 0 required");
  }
  if (!store.CreateSite(site)) return SendError(res, 409, "site " + site.id + " exists");
  SendJson(res, 201, SiteJson(site));
}

void Server::Impl::GetSites(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kContributor, Role::kReader})) return;
  json sites = json::array();
  for (const storage::Site& site : store.Sites()) sites.push_back(SiteJson(site));
  SendJson(res, 200, {{"sites", sites}});
}

void Server::Impl::GetKeys(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kAdmin})) return;
  json keys = json::array();
  for (const storage::KeyInfo& k : store.Keys()) keys.push_back(KeyJson(k));
  SendJson(res, 200, {{"keys", keys}});
}

void Server::Impl::DeleteKey(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kAdmin})) return;
  const std::optional<storage::KeyInfo> key =
      store.RevokeKey(std::stoll(req.matches[1].str()), UnixNowS());
  if (!key) return SendError(res, 404, "no such key");
  SendJson(res, 200, KeyJson(*key));
}

void Server::Impl::PostMeasurements(const Request& req, Response& res, const ContentReader& reader,
                                    bool& consumed) {
  const auto key = Authenticate(req, res, {Role::kContributor});
  if (!key) return;
  const auto site = SiteOrNotFound(req, res);
  if (!site) return;
  const std::string type = req.get_header_value("Content-Type");
  const bool csv = type.rfind("text/csv", 0) == 0;
  const bool is_json = type.rfind("application/json", 0) == 0;
  if (!csv && !is_json) {
    return SendError(res, 415, "Content-Type: text/csv or application/json required");
  }
  const std::string idempotency_key = req.get_header_value("Idempotency-Key");
  if (idempotency_key.size() > 255) {
    return SendError(res, 400, "Idempotency-Key: at most 255 characters");
  }
  std::string body;
  consumed = true;
  if (!ReadBody(req, res, reader, body)) return;
  formats::MeasurementRows rows;
  try {
    rows = csv ? formats::ReadMeasurementCsvRows(body, "body")
               : formats::ReadMeasurementJsonRows(body, "body");
  } catch (const formats::ParseError& e) {
    return SendError(res, 400, e.what());
  }
  json errors = json::array();
  for (const formats::RowError& e : rows.errors) {
    errors.push_back({{"line", e.line}, {"reason", e.reason}});
  }
  storage::NewBatch batch;
  batch.site_id = site->id;
  batch.contributor_id = key->contributor_id;
  batch.idempotency_key = idempotency_key;
  batch.body_sha256 = storage::Sha256Hex(body);
  batch.accepted = std::move(rows.accepted);
  batch.rejected = rows.rejected;
  batch.errors_json = errors.dump();
  batch.now_s = UnixNowS();
  const storage::BatchOutcome out = store.AddBatch(batch);
  if (out.idempotency_conflict) {
    return SendJson(
        res, 422,
        {{"error", "Idempotency-Key already used for a different body"}, {"batch", out.batch_id}});
  }
  if (!out.replayed) {
    metrics.Batch(out.accepted, out.rejected);
    worker.Wake();
  }
  SendJson(res, 202,
           {{"batch", out.batch_id},
            {"accepted", out.accepted},
            {"rejected", out.rejected},
            {"errors", json::parse(out.errors_json, nullptr, false)}});
}

void Server::Impl::GetMeasurements(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kAdmin})) return;
  const auto site = SiteOrNotFound(req, res);
  if (!site) return;
  std::ostringstream out;
  formats::WriteMeasurements(out, store.SiteMeasurements(site->id));
  res.set_content(out.str(), "text/csv");
}

void Server::Impl::GetBatch(const Request& req, Response& res) {
  const auto key = Authenticate(req, res, {Role::kContributor});
  if (!key) return;
  const std::optional<storage::BatchInfo> b =
      store.FindBatch(req.matches[1].str(), std::stoll(req.matches[2].str()));
  if (!b) return SendError(res, 404, "no such batch on this site");
  if (key->role != Role::kAdmin && key->contributor_id != b->contributor_id) {
    return SendError(res, 403, "only its contributor or an admin may read a batch");
  }
  SendJson(res, 200,
           {{"batch", b->batch_id},
            {"measurements", b->measurements},
            {"state", b->processed ? "mapped" : "pending"}});
}

void Server::Impl::GetStatus(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kContributor, Role::kReader})) return;
  const auto site = SiteOrNotFound(req, res);
  if (!site) return;
  const storage::SiteStatus s = store.Status(site->id);
  SendJson(res, 200,
           {{"measurements", s.measurements},
            {"aps", s.aps},
            {"pending_jobs", s.pending_jobs},
            {"batches", s.batches}});
}

void Server::Impl::GetAps(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kReader})) return;
  const auto site = SiteOrNotFound(req, res);
  if (!site) return;
  std::vector<formats::ApRecord> records = store.Map(site->id);
  const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
  if (format == "csv") {
    std::ostringstream out;
    formats::WriteApEstimates(out, records);
    return res.set_content(out.str(), "text/csv");
  }
  if (format == "geojson") {
    // WriteApGeoJson takes east/north coordinates about the origin: undo the site's rotation.
    const double c = std::cos(site->rotation_deg * std::numbers::pi / 180.0);
    const double s = std::sin(site->rotation_deg * std::numbers::pi / 180.0);
    for (formats::ApRecord& r : records) {
      const double x = r.x_m, y = r.y_m;
      r.x_m = c * x - s * y;
      r.y_m = s * x + c * y;
    }
    std::ostringstream out;
    formats::WriteApGeoJson(
        out, records,
        formats::GeodeticOrigin{site->origin_lat_deg, site->origin_lon_deg, site->origin_height_m});
    return res.set_content(out.str(), "application/geo+json");
  }
  if (format != "json") return SendError(res, 400, "format: json, csv or geojson");
  json aps = json::array();
  for (const formats::ApRecord& r : records) aps.push_back(formats::ApRecordJson(r));
  SendJson(res, 200, {{"site", site->id}, {"aps", aps}});
}

void Server::Impl::PostLocate(const Request& req, Response& res, const ContentReader& reader,
                              bool& consumed) {
  if (!Authenticate(req, res, {Role::kReader})) return;
  const auto site = SiteOrNotFound(req, res);
  if (!site) return;
  std::string body;
  consumed = true;
  if (!ReadBody(req, res, reader, body)) return;
  formats::GeolocateBody scan;
  try {
    scan = formats::ParseGeolocate(body);
  } catch (const formats::IchnaeaFieldError& e) {
    return SendError(res, 400, e.what());
  }
  const position::Fix fix = position::LocateScan(*MapOf(site->id), ToScan(scan.wifi));
  if (!fix.ok || fix.sites < kMinKnownSites) {
    return SendError(res, 404, "not found: fewer than 2 of the map's APs heard");
  }
  SendJson(res, 200,
           {{"x_m", fix.x_m},
            {"y_m", fix.y_m},
            {"floor", fix.has_floor ? json(fix.floor) : json(nullptr)},
            {"r95_m", fix.r95_m},
            {"flags", position::FixFlagNames(fix.flags)}});
}

void Server::Impl::DeleteContributor(const Request& req, Response& res) {
  if (!Authenticate(req, res, {Role::kAdmin})) return;
  const std::int64_t id = std::stoll(req.matches[1].str());
  if (!store.ContributorExists(id)) return SendError(res, 404, "no such contributor");
  const storage::EraseOutcome out = store.EraseContributor(id, UnixNowS());
  worker.Wake();
  SendJson(res, 200,
           {{"contributor", id},
            {"measurements_erased", out.measurements},
            {"batches_erased", out.batches}});
}

void Server::Impl::PostGeosubmit(const Request& req, Response& res, const ContentReader& reader,
                                 bool& consumed) {
  const auto key = Authenticate(req, res, {Role::kContributor}, true);
  if (!key) return;
  std::string body;
  consumed = true;
  if (!ReadBody(req, res, reader, body, true)) return;
  formats::GeosubmitBody submit;
  try {
    submit = formats::ParseGeosubmit(body);
  } catch (const formats::IchnaeaFieldError& e) {
    return SendJson(res, 400,
                    formats::IchnaeaErrorBody(400, "global", "parseError", e.what(), e.path()));
  }
  const std::vector<storage::Site> sites = store.Sites();
  std::map<std::string, std::vector<Measurement>> by_site;
  json errors = json::array();
  std::size_t rejected = submit.wifi_dropped, outside = 0;
  const double now_s = UnixNowS();
  for (std::size_t i = 0; i < submit.reports.size(); ++i) {
    const formats::IchnaeaReport& r = submit.reports[i];
    LocalPoint p;
    const storage::Site* site = SiteHolding(sites, r.latitude_deg, r.longitude_deg, &p);
    if (site == nullptr) {
      ++outside;
      rejected += r.wifi.size();
      if (errors.size() < formats::MeasurementRows::kMaxRowErrors) {
        errors.push_back({{"item", i}, {"reason", "position outside every site's extent"}});
      }
      continue;
    }
    const double t_s = std::isfinite(r.timestamp_s) ? r.timestamp_s : now_s;
    for (const formats::IchnaeaWifi& w : r.wifi) {
      Measurement m;
      m.t_s = t_s - w.age_s;
      m.bssid = w.bssid;
      m.ssid = w.ssid;
      m.freq_mhz = w.freq_mhz;
      m.rssi_dbm = w.rssi_dbm;
      m.x_m = p.x_m;
      m.y_m = p.y_m;
      m.e_m = std::isfinite(r.accuracy_m) ? r.accuracy_m : o.default_accuracy_m;
      m.device = "geosubmit";
      by_site[site->id].push_back(std::move(m));
    }
  }
  if (!submit.reports.empty() && outside == submit.reports.size()) {
    return SendJson(res, 400,
                    formats::IchnaeaErrorBody(400, "global", "outsideSites",
                                              "every report's position is outside every site's "
                                              "extent",
                                              "items[0].position"));
  }
  const std::string idempotency_key = req.get_header_value("Idempotency-Key");
  if (idempotency_key.size() > 200) {
    return SendJson(res, 400,
                    formats::IchnaeaErrorBody(400, "global", "parseError",
                                              "Idempotency-Key: at most 200 characters"));
  }
  std::size_t accepted = 0;
  json batches = json::array();
  for (auto& [site_id, rows] : by_site) {
    storage::NewBatch batch;
    batch.site_id = site_id;
    batch.contributor_id = key->contributor_id;
    // One batch per site; the key is made per site so that a retry replays each of them.
    if (!idempotency_key.empty()) {
      batch.idempotency_key = idempotency_key;
      batch.idempotency_key += '#';
      batch.idempotency_key += site_id;
    }
    batch.body_sha256 = storage::Sha256Hex(body);
    batch.accepted = std::move(rows);
    batch.errors_json = "[]";
    batch.now_s = now_s;
    const storage::BatchOutcome out = store.AddBatch(batch);
    if (out.idempotency_conflict) {
      return SendJson(res, 422,
                      formats::IchnaeaErrorBody(422, "global", "idempotencyConflict",
                                                "Idempotency-Key already used for a different "
                                                "body"));
    }
    if (!out.replayed) metrics.Batch(out.accepted, 0);
    accepted += out.accepted;
    batches.push_back({{"site", site_id}, {"batch", out.batch_id}});
  }
  worker.Wake();
  // ichnaea answers {} on success; the extra members are ignored by its clients.
  SendJson(res, 200,
           {{"accepted", accepted},
            {"rejected", rejected},
            {"reports_dropped", submit.reports_dropped},
            {"batches", batches},
            {"errors", errors}});
}

void Server::Impl::PostGeolocate(const Request& req, Response& res, const ContentReader& reader,
                                 bool& consumed) {
  if (!Authenticate(req, res, {Role::kReader}, true)) return;
  std::string body;
  consumed = true;
  if (!ReadBody(req, res, reader, body, true)) return;
  formats::GeolocateBody query;
  try {
    query = formats::ParseGeolocate(body);
  } catch (const formats::IchnaeaFieldError& e) {
    return SendJson(res, 400,
                    formats::IchnaeaErrorBody(400, "global", "parseError", e.what(), e.path()));
  }
  // The site: the one whose map knows most of the heard BSSIDs.
  const std::vector<storage::Site> sites = store.Sites();
  const storage::Site* best = nullptr;
  std::shared_ptr<const position::ApMap> best_map;
  std::size_t best_known = 0;
  for (const storage::Site& site : sites) {
    std::shared_ptr<const position::ApMap> map = MapOf(site.id);
    std::size_t known = 0;
    for (const formats::IchnaeaWifi& w : query.wifi) known += map->Find(w.bssid) ? 1 : 0;
    if (known > best_known) {
      best = &site;
      best_map = std::move(map);
      best_known = known;
    }
  }
  const auto not_found = [&] {
    SendJson(res, 404, formats::IchnaeaErrorBody(404, "geolocation", "notFound", "Not found"));
  };
  if (best == nullptr || best_known < kMinKnownSites) return not_found();
  const position::Fix fix = position::LocateScan(*best_map, ToScan(query.wifi));
  if (!fix.ok || fix.sites < kMinKnownSites) return not_found();
  double lat = 0.0, lng = 0.0;
  ToWgs84(*best, {fix.x_m, fix.y_m}, lat, lng);
  SendJson(res, 200, {{"location", {{"lat", lat}, {"lng", lng}}}, {"accuracy", fix.r95_m}});
}

void Server::Impl::GetMetrics(const Request&, Response& res) {
  std::string text = metrics.Render();
  text += "# HELP apmap_pending_jobs Dirty BSSIDs waiting for re-estimation, by site.\n";
  text += "# TYPE apmap_pending_jobs gauge\n";
  std::string measurements =
      "# HELP apmap_measurements Stored measurements, by site.\n# TYPE apmap_measurements gauge\n";
  std::string aps = "# HELP apmap_aps APs in the served map, by site.\n# TYPE apmap_aps gauge\n";
  std::string outvoted =
      "# HELP apmap_aps_outvoted APs of the served map with a contributor's readings left out "
      "as disagreeing with the others (poisoning guard), by site.\n"
      "# TYPE apmap_aps_outvoted gauge\n";
  std::string moved =
      "# HELP apmap_aps_moved APs of the served map blocked as moved (ichnaea's rule), by site.\n"
      "# TYPE apmap_aps_moved gauge\n";
  for (const storage::Site& site : store.Sites()) {
    const storage::SiteStatus s = store.Status(site.id);
    text += "apmap_pending_jobs{site=\"" + site.id + "\"} " + std::to_string(s.pending_jobs) + "\n";
    measurements +=
        "apmap_measurements{site=\"" + site.id + "\"} " + std::to_string(s.measurements) + "\n";
    aps += "apmap_aps{site=\"" + site.id + "\"} " + std::to_string(s.aps) + "\n";
    std::size_t n_outvoted = 0, n_moved = 0;
    for (const formats::ApRecord& r : store.Map(site.id)) {
      n_outvoted += HasFlag(r.flags, "outvoted") ? 1 : 0;
      n_moved += HasFlag(r.flags, "moved") ? 1 : 0;
    }
    outvoted += "apmap_aps_outvoted{site=\"" + site.id + "\"} " + std::to_string(n_outvoted) + "\n";
    moved += "apmap_aps_moved{site=\"" + site.id + "\"} " + std::to_string(n_moved) + "\n";
  }
  res.set_content(text + measurements + aps + outvoted + moved, "text/plain; version=0.0.4");
}

Server::Server(storage::Store& store, ServerOptions options)
    : impl_(std::make_unique<Impl>(store, std::move(options))) {}

Server::~Server() { Stop(); }

int Server::Bind() {
  const int port =
      impl_->o.port == 0
          ? impl_->http.bind_to_any_port(impl_->o.host)
          : (impl_->http.bind_to_port(impl_->o.host, impl_->o.port) ? impl_->o.port : -1);
  if (port < 0) {
    throw std::runtime_error("cannot listen on " + impl_->o.host + ":" +
                             std::to_string(impl_->o.port));
  }
  if (impl_->o.run_worker && !impl_->worker_started) {
    impl_->store.ReleaseLeases(impl_->o.worker.owner);
    impl_->worker.Start();
    impl_->worker_started = true;
  }
  return port;
}

void Server::Run() { impl_->http.listen_after_bind(); }

void Server::Stop() {
  impl_->http.stop();
  if (impl_->worker_started) {
    impl_->worker.Stop();
    impl_->worker_started = false;
  }
}

}  // namespace apmap::server
