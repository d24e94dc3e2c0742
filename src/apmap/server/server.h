// The crowdsourcing HTTP server of issue 11 (docs/server.md): phones submit measurements, the
// AP map is kept current by the re-estimation worker (map_worker.h), readers get the map and
// positions. cpp-httplib (blocking, a thread pool: the store's calls are blocking too).
//
// Routes (roles: admin may do everything; 401 without a known, unrevoked key, 403 for a wrong
// role):
//   POST   /v1/sites                              admin        create a site (local frame)
//   GET    /v1/sites                              any key      the sites and their frames
//   GET    /v1/keys                               admin        every key (never the key itself)
//   DELETE /v1/keys/{id}                          admin        revoke a key (then 401)
//   POST   /v1/sites/{site}/measurements          contributor  CSV or JSON rows → 202 batch
//   GET    /v1/sites/{site}/measurements          admin        the raw rows (personal data)
//   GET    /v1/sites/{site}/batches/{batch}       the contributor who sent it, admin
//   GET    /v1/sites/{site}/status                any key
//   GET    /v1/sites/{site}/aps[?format=csv|geojson]  reader
//   POST   /v1/sites/{site}/locate                reader       a scan → x_m, y_m, floor, r95_m
//   DELETE /v1/contributors/{id}                  admin        erase a contributor's rows
//   POST   /v2/geosubmit                          contributor  ichnaea reports (WGS84)
//   POST   /v1/geolocate                          reader       ichnaea query → lat, lng, accuracy
//   GET    /healthz, /metrics                     no key
// Limits: a body larger than max_body_bytes (after gzip/deflate inflation) is 413; more than
// the rate limit per key is 429 with Retry-After.
//
// Request handlers never let an exception out: a store failure is 500 with a message, bad
// input 400/413/415/422 as documented in docs/server.md.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "apmap/server/map_worker.h"
#include "apmap/server/rate_limiter.h"
#include "apmap/server/static_files.h"
#include "apmap/storage/store.h"

namespace apmap::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                        // 0: any free port (Bind returns it)
  int threads = 8;                        // HTTP worker threads, ≥ 1
  std::size_t max_body_bytes = 8u << 20;  // after inflation, bytes, ≥ 1 (413 beyond)
  RateLimit rate_limit;                   // per key
  int keep_alive_max_count = 100;         // requests per connection, ≥ 1
  int keep_alive_timeout_s = 5;           // idle keep-alive connection closed after, s
  int read_timeout_s = 10, write_timeout_s = 10;
  double default_accuracy_m = 10.0;  // geosubmit position without accuracy: e_m, m
  bool run_worker = true;            // re-estimate inside this process
  WorkerSettings worker;
  // The web map under /map/ (static_files.h): its page, Leaflet, optional floor images.
  StaticFilesOptions web_map;
};

class Server {
 public:
  // Throws std::invalid_argument for options outside their ranges.
  Server(storage::Store& store, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds the socket and starts the worker; returns the port (the real one for port 0).
  // Throws std::runtime_error when the address cannot be bound.
  int Bind();
  // Serves until Stop() (from any thread or a signal-watching thread). Bind first.
  void Run();
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apmap::server
