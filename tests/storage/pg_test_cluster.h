// The throwaway PostgreSQL cluster of tests/storage/with_pg_cluster.sh, which sets
// APMAP_TEST_PG_SOCKET_DIR (initdb in a temp dir, unix socket only): one fresh database per
// test. Without the variable the PostgreSQL tests skip.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <pqxx/pqxx>
#include <string>

namespace apmap::storage::test_util {

inline const char* SocketDir() { return std::getenv("APMAP_TEST_PG_SOCKET_DIR"); }

inline constexpr const char* kNoClusterMessage =
    "no test cluster: run through tests/storage/with_pg_cluster.sh";

inline std::string Conninfo(const std::string& dbname) {
  return std::string("host=") + SocketDir() + " user=postgres dbname=" + dbname;
}

// A new, empty database in the test cluster; its conninfo.
inline std::string FreshDatabase() {
  static std::atomic<int> counter{0};
  const std::string name =
      "apmap_t" + std::to_string(getpid()) + "_" + std::to_string(counter.fetch_add(1));
  pqxx::connection c(Conninfo("postgres"));
  pqxx::nontransaction tx(c);
  tx.exec("CREATE DATABASE " + name);
  return Conninfo(name);
}

inline std::size_t Scalar(const std::string& conninfo, const std::string& sql) {
  pqxx::connection c(conninfo);
  pqxx::work tx(c);
  return tx.exec(sql)[0][0].as<std::size_t>();
}

}  // namespace apmap::storage::test_util
