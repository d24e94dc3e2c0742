// The crowdsourcing server's persistent state (issue 11), behind one abstract interface so that
// the SQLite store (sqlite_store.h, the default) and a PostgreSQL store (later) are
// interchangeable. Both use the schema of migrations.h.
//
// What every implementation promises:
// * Durability: when a mutating call returns, its effect is committed and survives a crash of
//   the process or the machine (SQLite: WAL + synchronous=FULL; PostgreSQL: fsync on commit).
//   When it throws, nothing of it is stored.
// * Atomicity of a batch: AddBatch stores the batch row, all its accepted measurements, its
//   stored response and the dirty marks of its BSSIDs in one transaction — all or nothing.
// * Idempotency: AddBatch with an idempotency key the contributor has used before stores
//   nothing and returns the first call's outcome (replayed = true), also when the two calls
//   race; a different body under the same key is a conflict (idempotency_conflict = true).
// * Jobs with leases: ClaimJobs hands every pending dirty BSSID of a site whose lease is free
//   or expired to one owner until lease_until_s; PublishMap replaces the site's served map,
//   stores the given moved-AP block states and completes exactly the claimed jobs whose
//   generation is unchanged (a batch that dirtied a BSSID again after the claim leaves its job
//   pending), in one transaction. A crashed worker's jobs become claimable again when the
//   lease expires.
// * Thread safety: every method may be called from any thread concurrently; reads do not wait
//   for each other (SQLite: a pool of reader connections in WAL mode).
// * Keys are stored only as SHA-256 hashes (key_hash.h); a key itself is never stored. A
//   revoked key stays stored with its revocation time.
//
// Errors: StoreError (a message with the operation, the cause and for SQLite the file name).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/no_value.h"
#include "apmap/formats/aps/ap_files.h"
#include "apmap/locate/moved_ap.h"

namespace apmap::storage {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A site: the local frame of thesis ch. 5 anchored in WGS84. With rotation 0, x points east and
// y north; the local frame is the east-north frame rotated by rotation_deg about z
// (counter-clockwise, docs/notation.md).
struct Site {
  std::string id;                // 1..64 characters of [A-Za-z0-9_.-]
  double origin_lat_deg = 0.0;   // [-90, 90]
  double origin_lon_deg = 0.0;   // [-180, 180]
  double origin_height_m = 0.0;  // ellipsoidal height of the origin, m
  double rotation_deg = 0.0;     // (-360, 360)
  double extent_m = 5000.0;      // WGS84 points within this distance of the origin belong here, > 0
};

enum class Role { kContributor, kReader, kAdmin };
std::string_view RoleName(Role role);
std::optional<Role> RoleFromName(std::string_view name);

struct KeyInfo {
  std::int64_t key_id = 0;
  std::int64_t contributor_id = 0;  // every key belongs to one contributor (its owner)
  std::string name;
  Role role = Role::kReader;
  double created_s = 0.0;       // Unix s
  double revoked_s = kNoValue;  // Unix s; NaN while the key is valid

  bool revoked() const { return std::isfinite(revoked_s); }
};

// One submitted batch as the server hands it to AddBatch.
struct NewBatch {
  std::string site_id;
  std::int64_t contributor_id = 0;
  std::string idempotency_key;  // empty: none
  std::string body_sha256;      // hex hash of the request body (idempotency conflict check)
  std::vector<Measurement> accepted;
  std::size_t rejected = 0;
  std::string errors_json;  // the response's "errors" array, stored with the batch
  double now_s = 0.0;       // Unix time
};

struct BatchOutcome {
  std::int64_t batch_id = 0;
  std::size_t accepted = 0, rejected = 0;
  std::string errors_json;
  bool replayed = false;              // the idempotency key was seen before: nothing stored
  bool idempotency_conflict = false;  // ... with a different body
};

struct BatchInfo {
  std::int64_t batch_id = 0;
  std::int64_t contributor_id = 0;
  std::string site_id;
  std::size_t measurements = 0;  // rows stored (0 after the contributor was erased)
  bool processed = false;        // none of its BSSIDs has a pending job
};

// Every stored measurement of a site with where it came from, in storage order (the order
// they were accepted); the four vectors have one entry per row.
struct SiteRows {
  std::vector<Measurement> measurements;
  std::vector<std::int64_t> contributor_ids;  // who sent it (its batch's contributor)
  std::vector<std::int64_t> batch_ids;        // its batch; ids grow in commit order
  std::vector<double> received_s;             // Unix time its batch was stored
};

struct SiteStatus {
  std::size_t measurements = 0, aps = 0, pending_jobs = 0, batches = 0;
};

struct ClaimedJob {
  std::string bssid;
  std::int64_t generation = 0;
};

struct EraseOutcome {
  std::size_t measurements = 0;  // rows erased
  std::size_t batches = 0;
};

class Store {
 public:
  virtual ~Store() = default;

  // --- sites ---------------------------------------------------------------------------------
  // false when a site with this id exists (nothing changed).
  virtual bool CreateSite(const Site& site) = 0;
  virtual std::optional<Site> FindSite(std::string_view id) = 0;
  virtual std::vector<Site> Sites() = 0;

  // --- keys and contributors -------------------------------------------------------------------
  // Creates a contributor named name and a key (given by its SHA-256 hex) for it.
  virtual KeyInfo AddKey(std::string_view key_sha256_hex, std::string_view name, Role role,
                         double now_s) = 0;
  // The key with this hash, also when revoked (the caller refuses it then).
  virtual std::optional<KeyInfo> FindKey(std::string_view key_sha256_hex) = 0;
  // Every key, revoked ones included, by key id. Keys themselves are never stored.
  virtual std::vector<KeyInfo> Keys() = 0;
  // Revokes a key from now_s on: it no longer authenticates. Revoking a revoked key keeps its
  // first revocation time. nullopt when there is no such key; else the key as stored now.
  virtual std::optional<KeyInfo> RevokeKey(std::int64_t key_id, double now_s) = 0;
  virtual bool ContributorExists(std::int64_t contributor_id) = 0;

  // --- batches and measurements --------------------------------------------------------------
  virtual BatchOutcome AddBatch(const NewBatch& batch) = 0;
  virtual std::optional<BatchInfo> FindBatch(std::string_view site_id, std::int64_t batch_id) = 0;
  // Every stored measurement of the site in storage order (the order they were accepted).
  virtual SiteRows SiteMeasurementRows(std::string_view site_id) = 0;
  std::vector<Measurement> SiteMeasurements(std::string_view site_id) {
    return SiteMeasurementRows(site_id).measurements;
  }
  virtual SiteStatus Status(std::string_view site_id) = 0;
  // Erases every measurement and batch of the contributor and marks the BSSIDs they touched
  // dirty (so that the map is re-estimated without them). Keys stay (revoke separately).
  virtual EraseOutcome EraseContributor(std::int64_t contributor_id, double now_s) = 0;

  // --- jobs and the served map ---------------------------------------------------------------
  // Sites that have pending jobs (claimable or not).
  virtual std::vector<std::string> SitesWithPendingJobs() = 0;
  // Frees the leases held by owner (a worker restarting under the same name after a crash
  // takes its jobs back at once instead of waiting for the lease to expire).
  virtual void ReleaseLeases(std::string_view owner) = 0;
  virtual std::vector<ClaimedJob> ClaimJobs(std::string_view site_id, std::string_view owner,
                                            double now_s, double lease_s) = 0;
  // Replaces the site's whole served map with aps, stores blocks (each replaces the stored
  // state of its BSSID; BSSIDs not given keep theirs) and completes the claimed jobs (see
  // above) in one transaction.
  virtual void PublishMap(std::string_view site_id, const std::vector<formats::ApRecord>& aps,
                          std::string_view owner, const std::vector<ClaimedJob>& jobs,
                          const std::vector<locate::ApBlock>& blocks) = 0;
  void PublishMap(std::string_view site_id, const std::vector<formats::ApRecord>& aps,
                  std::string_view owner, const std::vector<ClaimedJob>& jobs) {
    PublishMap(site_id, aps, owner, jobs, {});
  }
  // The moved-AP block state of every BSSID of the site blocked at least once, by BSSID.
  virtual std::vector<locate::ApBlock> ApBlocks(std::string_view site_id) = 0;
  virtual std::vector<formats::ApRecord> Map(std::string_view site_id) = 0;
};

}  // namespace apmap::storage
