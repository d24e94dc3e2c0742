// apmap serve, apmap keys add|list|revoke: the crowdsourcing server (issue 11; docs/server.md).
// Thin: parse the options, open the store, run apmap::server::Server until SIGTERM or SIGINT.
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apmap/server/map_worker.h"
#include "apmap/server/server.h"
#include "apmap/storage/key_hash.h"
#include "apmap/storage/sqlite_store.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"
#include "server_store.h"

namespace apmap::cli {
namespace {

struct ServeOptions {
  std::string db, postgres, listen = "127.0.0.1:8080";
  server::ServerOptions server;
  double max_body_mib = 8.0;
};

void ParseListen(const std::string& listen, server::ServerOptions& o) {
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon + 1 == listen.size()) {
    throw CommandError("--listen: HOST:PORT expected, got '" + listen + "'", 2);
  }
  std::string host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  int port = -1;
  try {
    std::size_t used = 0;
    port = std::stoi(listen.substr(colon + 1), &used);
    if (used != listen.size() - colon - 1) port = -1;
  } catch (const std::exception&) {
    port = -1;
  }
  if (host.empty() || port < 0 || port > 65535) {
    throw CommandError("--listen: HOST:PORT with PORT in [0, 65535] expected, got '" + listen + "'",
                       2);
  }
  o.host = host;
  o.port = port;
}

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

void RunServe(ServeOptions o) {
  ParseListen(o.listen, o.server);
  o.server.max_body_bytes = static_cast<std::size_t>(o.max_body_mib * 1024.0 * 1024.0);
  // One worker per SQLite file: its lease owner is the host's serve process, so a restart
  // after a crash takes the old leases back at once (Server::Bind releases them).
  o.server.worker.owner = "serve@" + HostName();
  // On PostgreSQL several serve processes may share the store: one lease owner each.
  if (!o.postgres.empty()) o.server.worker.owner += ":" + std::to_string(getpid());
  // Signals are taken by one thread with sigwait (blocked everywhere else; the server's
  // threads inherit the mask), which stops the server: no work in a signal handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::unique_ptr<storage::Store> store = OpenServerStore(o.db, o.postgres, o.server.threads + 1);
  std::unique_ptr<server::Server> srv;
  try {
    srv = std::make_unique<server::Server>(*store, o.server);
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what(), 2);
  }
  const int port = srv->Bind();
  // A signal may come before Run() is listening, when Stop() has nothing to stop yet: the
  // watcher repeats Stop() until Run() has returned.
  std::atomic<bool> run_returned{false};
  std::thread watcher([&srv, &signals, &run_returned] {
    int sig = 0;
    sigwait(&signals, &sig);
    while (!run_returned) {
      srv->Stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  std::cerr << "apmap serve: " << (o.postgres.empty() ? o.db : "postgres") << " (schema version "
            << storage::KnownSchemaVersion() << ")\n";
  const bool v6 = o.server.host.find(':') != std::string::npos;
  std::cout << "listening on http://" << (v6 ? "[" : "") << o.server.host << (v6 ? "]" : "") << ":"
            << port << std::endl;
  srv->Run();
  run_returned = true;
  pthread_kill(watcher.native_handle(), SIGUSR1);  // wakes the watcher if Run ended by itself
  watcher.join();
  srv->Stop();
  std::cerr << "apmap serve: stopped\n";
}

struct KeyOptions {
  std::string db, postgres, name, role;
  std::int64_t key_id = 0;
  bool json = false;
};

void RunKeysAdd(const KeyOptions& o) {
  const std::optional<storage::Role> role = storage::RoleFromName(o.role);
  if (!role) throw CommandError("--role: contributor, reader or admin", 2);
  if (o.name.empty() || o.name.size() > 200) throw CommandError("--name: 1 to 200 characters", 2);
  std::unique_ptr<storage::Store> store = OpenServerStore(o.db, o.postgres);
  const std::string key = storage::NewApiKey();
  const storage::KeyInfo info =
      store->AddKey(storage::Sha256Hex(key), o.name, *role, server::UnixNowS());
  std::cerr << "apmap keys: key " << info.key_id << " for contributor " << info.contributor_id
            << " (" << o.name << ", " << o.role << "); shown once, store it now\n";
  std::cout << key << '\n';
}

std::string TimeText(double t_s) {
  return std::isfinite(t_s) ? std::to_string(std::llround(t_s)) : std::string("-");
}

void RunKeysList(const KeyOptions& o) {
  std::unique_ptr<storage::Store> store = OpenServerStore(o.db, o.postgres);
  const std::vector<storage::KeyInfo> keys = store->Keys();
  if (o.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const storage::KeyInfo& k : keys) {
      list.push_back({{"id", k.key_id},
                      {"contributor", k.contributor_id},
                      {"name", k.name},
                      {"role", storage::RoleName(k.role)},
                      {"created_s", k.created_s},
                      {"revoked_s", k.revoked() ? nlohmann::json(k.revoked_s) : nullptr}});
    }
    PrintJson({{"keys", list}});
    return;
  }
  std::cout << "id\tcontributor\trole\tcreated_s\trevoked_s\tname\n";
  for (const storage::KeyInfo& k : keys) {
    std::cout << k.key_id << '\t' << k.contributor_id << '\t' << storage::RoleName(k.role) << '\t'
              << TimeText(k.created_s) << '\t' << TimeText(k.revoked_s) << '\t' << k.name << '\n';
  }
}

void RunKeysRevoke(const KeyOptions& o) {
  std::unique_ptr<storage::Store> store = OpenServerStore(o.db, o.postgres);
  const std::optional<storage::KeyInfo> k = store->RevokeKey(o.key_id, server::UnixNowS());
  if (!k) throw CommandError("keys revoke: no key " + std::to_string(o.key_id), 1);
  std::cerr << "apmap keys: key " << k->key_id << " (" << k->name << ", "
            << storage::RoleName(k->role) << ") revoked at " << TimeText(k->revoked_s)
            << " (Unix s); it gets 401 from now on\n";
}

}  // namespace

void RegisterServeCommands(CLI::App& app) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* serve = app.add_subcommand("serve", "Run the crowdsourcing server (docs/server.md)");
  serve->add_option("--db", o->db, "SQLite database file (created when absent)");
  serve->add_option("--postgres", o->postgres, "PostgreSQL conninfo instead of --db");
  serve->add_option("--listen", o->listen, "HOST:PORT to listen on; port 0 = any free port")
      ->capture_default_str();
  serve->add_option("--threads", o->server.threads, "HTTP worker threads")
      ->check(InRange(1, 256))
      ->capture_default_str();
  serve->add_option("--max-body-mib", o->max_body_mib, "request body limit after inflation, MiB")
      ->check(InRange(0.001, 1024.0, "MiB"))
      ->capture_default_str();
  serve->add_option("--rate", o->server.rate_limit.rate_per_s, "requests per second per key")
      ->check(InRange(0.001, 1e6))
      ->capture_default_str();
  serve->add_option("--burst", o->server.rate_limit.burst, "rate-limit bucket size, requests")
      ->check(InRange(1.0, 1e6))
      ->capture_default_str();
  serve
      ->add_option("--locate-threads", o->server.worker.locate_threads,
                   "re-estimation threads (0: all cores)")
      ->check(InRange(0, 1024));
  serve->add_option("--lease", o->server.worker.lease_s, "job lease, s")
      ->check(InRange(1.0, 86400.0, "s"))
      ->capture_default_str();
  serve->add_flag("--no-worker{false}", o->server.run_worker,
                  "no re-estimation in this process (PostgreSQL: `apmap worker` hosts do it)");
  o->server.web_map.web_root = server::DefaultWebRoot();
  o->server.web_map.leaflet_dir = server::DefaultLeafletDir();
  serve->add_option("--web-root", o->server.web_map.web_root, "the web map's folder (/map/)")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  serve
      ->add_option("--leaflet-dir", o->server.web_map.leaflet_dir,
                   "Leaflet's folder (/map/leaflet/)")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  serve
      ->add_option("--floor-dir", o->server.web_map.floor_dir,
                   "floor images: DIR/SITE/floors.json and its images (/map/sites/)")
      ->check(CLI::ExistingDirectory);
  serve->callback([o]() { RunServe(*o); });

  auto k = std::make_shared<KeyOptions>();
  CLI::App* keys = app.add_subcommand("keys", "API keys of the server");
  keys->require_subcommand(1);
  CLI::App* add = keys->add_subcommand("add", "Create a contributor and print its new key");
  add->add_option("--db", k->db, "SQLite database file");
  add->add_option("--postgres", k->postgres, "PostgreSQL conninfo instead of --db");
  add->add_option("--name", k->name, "who the key is for")->required();
  add->add_option("--role", k->role, "contributor | reader | admin")
      ->required()
      ->check(CLI::IsMember({"contributor", "reader", "admin"}));
  add->callback([k]() { RunKeysAdd(*k); });
  CLI::App* list = keys->add_subcommand("list", "List every key (never the key itself)");
  list->add_option("--db", k->db, "SQLite database file");
  list->add_option("--postgres", k->postgres, "PostgreSQL conninfo instead of --db");
  list->add_flag("--json", k->json, "print one JSON document");
  list->callback([k]() { RunKeysList(*k); });
  CLI::App* revoke =
      keys->add_subcommand("revoke", "Revoke a key by its id (`keys list`): it gets 401");
  revoke->add_option("--db", k->db, "SQLite database file");
  revoke->add_option("--postgres", k->postgres, "PostgreSQL conninfo instead of --db");
  revoke->add_option("id", k->key_id, "key id")->required()->check(InRange(1, 1e18));
  revoke->callback([k]() { RunKeysRevoke(*k); });
}

}  // namespace apmap::cli
