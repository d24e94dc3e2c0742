// Rows and batches the storage tests store (the contract, store_contract_test.cc, and the
// store-specific tests): one reading of a BSSID on floor 3 and a batch of them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/storage/key_hash.h"
#include "apmap/storage/store.h"

namespace apmap::storage::test_util {

inline Measurement Row(const std::string& bssid, double rssi_dbm, double x_m) {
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

inline NewBatch Batch(std::int64_t contributor, std::vector<Measurement> rows, std::string key = {},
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

inline std::string SiteName(int i) {
  std::string name = "site";
  name.append(std::to_string(i));
  return name;
}

}  // namespace apmap::storage::test_util
