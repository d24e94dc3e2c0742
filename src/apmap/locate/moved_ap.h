// Moved APs, after the station blocklist of Mozilla's location service ichnaea (its
// docs/algo/observations.rst, "Blocked Stations" and "Updating Stations"; ichnaea/data/
// station.py). Pure: the readings of a site with their batches, the stored block state, the
// time; out come which readings to use, the new block state and a row for each blocked AP.
//
// ichnaea keeps, per station, a block count and the date of the last block. New observations
// that are further apart than a maximum distance ("consistent position?") or that, together
// with the station's stored extent, span more than it ("position agrees?") block the station:
// its position is dropped, block_count + 1, block_last = today. While blocked (48 hours after
// block_last), its observations are dropped, not processed. A station blocked more times than
// its age in 30-day months stays blocked long-term (a mobile hotspot). After a block the
// station is learnt afresh from the observations that come after it.
//
// Here the map is re-estimated from every stored reading, so "the station's stored extent"
// is the extent of the readings the AP's current position rests on: per BSSID (all floors),
// the usable readings of batches after forget_through_batch (at first: all). Both of ichnaea's
// tests are then one: those readings' bounding-box diagonal (ichnaea's box_distance) exceeds
// max_distance_m. Then:
//   * a block: block_count + 1, block_first_s (first block), block_last_s = now; every
//     reading of the BSSID stored so far is forgotten (forget_through_batch = its newest
//     batch): they describe a place the AP has left, or a transmitter that is not fixed;
//   * while blocked (now < block_last_s + block_s, or long-term: block_count ≥ 2 and
//     block_count > whole 30-day months since the BSSID's first reading), readings that
//     arrive are forgotten the same way (ichnaea drops them);
//   * after the block, the readings of later batches give the AP a fresh position; it is
//     blocked again if they too spread beyond max_distance_m.
// A blocked AP stays in the served map without a position, flagged moved|no_estimate, with a
// note saying why and until when; positioning cannot use it (it has no position).
//
// Distances (ichnaea: 5 km for WiFi, 100 m for Bluetooth; GNSS positions outdoors, where a WiFi
// AP is heard across a street block and GPS errors are tens of metres). An indoor site's local
// frame is building scale: with the thesis' C = −30 dBm, n = 3.25 (the survey simulation's
// line of sight across the atrium, n = 3.75 − 0.5) and a sensitivity of −95 dBm, an AP is heard
// to 10^(65/32.5) = 100 m, so two readings of one fixed AP are at most ~200 m apart; the
// dead-reckoned positions add drift of a few per cent of the distance walked (thesis §8.4).
// max_distance_m = 250 m is locate's own `spread` limit (hygiene.h), so one number says "too
// far apart to be one fixed AP". A move within a building by less than that is not detected
// (nor is it by ichnaea); the map simply follows the readings. Times: ichnaea's documented
// 48 hours and 30-day months; the floor of one temporary block before a long-term one is
// ours (read literally, "more blocks than months tracked" would block a new AP long-term at
// its first move).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/ap_result.h"

namespace apmap::locate {

struct MovedApSettings {
  double max_distance_m = 250.0;    // readings further apart: not one fixed AP, m, > 0
  double block_s = 48.0 * 3600.0;   // a temporary block lasts, s, ≥ 0
  double month_s = 30.0 * 86400.0;  // the long-term rule's month, s, > 0

  void Validate() const;  // throws std::invalid_argument
};

// What is stored per BSSID once it has been blocked (times: Unix s, the caller's clock).
struct ApBlock {
  std::string bssid;
  int block_count = 0;                    // ≥ 1 once stored
  double block_first_s = 0.0;             // the first block
  double block_last_s = 0.0;              // the latest block
  std::int64_t forget_through_batch = 0;  // readings of batches ≤ this are not used for it
};

struct MovedApResult {
  std::vector<unsigned char> keep;  // per input reading: 1 use it, 0 forgotten or not considered
  std::vector<ApBlock> blocks;      // the state of every BSSID blocked now (to store)
  std::vector<ApResult> blocked;    // one row per BSSID blocked now (no position), by BSSID
  std::size_t new_blocks = 0;       // blocks (moves) detected in this call
};

// measurements, batch_ids (ids grow in commit order) and received_s (Unix s the batch was
// stored) are parallel; considered[k] = 0 leaves reading k out of the spread test and of the
// result (e.g. a poisoner's readings, contributor_consensus.h), empty = all considered.
// blocks: the stored state (any order). Throws std::invalid_argument for mismatched lengths.
MovedApResult ApplyMovedApRule(std::span<const Measurement> measurements,
                               std::span<const std::int64_t> batch_ids,
                               std::span<const double> received_s,
                               std::span<const unsigned char> considered,
                               std::span<const ApBlock> blocks, double now_s,
                               const MovedApSettings& settings = {});

// 1 for the readings the stored blocks have not forgotten (batch after their BSSID's
// forget_through_batch), 0 for the others.
std::vector<unsigned char> NotForgotten(std::span<const Measurement> measurements,
                                        std::span<const std::int64_t> batch_ids,
                                        std::span<const ApBlock> blocks);

}  // namespace apmap::locate
