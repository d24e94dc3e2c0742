#include "apmap/locate/moved_ap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string_view>

#include "apmap/locate/hygiene.h"

namespace apmap::locate {
namespace {

std::string Seconds(double t_s) { return std::to_string(std::llround(t_s)); }

// Whole 30-day months from first_s to now_s (0 before a month has passed).
long long Months(double first_s, double now_s, double month_s) {
  return now_s > first_s ? static_cast<long long>(std::floor((now_s - first_s) / month_s)) : 0;
}

struct Bssid {
  std::vector<std::size_t> rows;
  double first_seen_s = std::numeric_limits<double>::infinity();
  std::int64_t newest_batch = 0;
};

}  // namespace

void MovedApSettings::Validate() const {
  if (!(max_distance_m > 0.0) || !(block_s >= 0.0) || !(month_s > 0.0) ||
      !std::isfinite(max_distance_m) || !std::isfinite(block_s) || !std::isfinite(month_s)) {
    throw std::invalid_argument(
        "moved APs: finite max_distance_m > 0, block_s >= 0 and month_s > 0 required");
  }
}

std::vector<unsigned char> NotForgotten(std::span<const Measurement> measurements,
                                        std::span<const std::int64_t> batch_ids,
                                        std::span<const ApBlock> blocks) {
  if (batch_ids.size() != measurements.size()) {
    throw std::invalid_argument("moved APs: one batch id per measurement required");
  }
  std::map<std::string_view, std::int64_t> forget;
  for (const ApBlock& b : blocks) forget[b.bssid] = b.forget_through_batch;
  std::vector<unsigned char> keep(measurements.size(), 1);
  for (std::size_t k = 0; k < measurements.size(); ++k) {
    const auto it = forget.find(measurements[k].bssid);
    if (it != forget.end() && batch_ids[k] <= it->second) keep[k] = 0;
  }
  return keep;
}

MovedApResult ApplyMovedApRule(std::span<const Measurement> measurements,
                               std::span<const std::int64_t> batch_ids,
                               std::span<const double> received_s,
                               std::span<const unsigned char> considered,
                               std::span<const ApBlock> blocks, double now_s,
                               const MovedApSettings& settings) {
  settings.Validate();
  if (batch_ids.size() != measurements.size() || received_s.size() != measurements.size() ||
      (!considered.empty() && considered.size() != measurements.size())) {
    throw std::invalid_argument(
        "moved APs: one batch id, time and considered flag per measurement required");
  }
  MovedApResult result;
  result.keep = NotForgotten(measurements, batch_ids, blocks);
  if (!considered.empty()) {
    for (std::size_t k = 0; k < measurements.size(); ++k) result.keep[k] &= considered[k];
  }
  std::map<std::string, Bssid> by_bssid;
  for (std::size_t k = 0; k < measurements.size(); ++k) {
    Bssid& b = by_bssid[measurements[k].bssid];
    b.rows.push_back(k);
    b.first_seen_s = std::min(b.first_seen_s, received_s[k]);
    b.newest_batch = std::max(b.newest_batch, batch_ids[k]);
  }
  std::map<std::string_view, const ApBlock*> stored;
  for (const ApBlock& b : blocks) stored[b.bssid] = &b;
  for (const auto& [bssid, b] : by_bssid) {
    ApBlock state;
    state.bssid = bssid;
    if (const auto it = stored.find(bssid); it != stored.end()) state = *it->second;
    const bool long_term = state.block_count >= 2 &&
                           state.block_count > Months(b.first_seen_s, now_s, settings.month_s);
    const bool temporary = state.block_count >= 1 && now_s < state.block_last_s + settings.block_s;
    std::string why;
    if (long_term || temporary) {
      why = long_term ? "blocked long-term as moved: " + std::to_string(state.block_count) +
                            " blocks in " +
                            std::to_string(Months(b.first_seen_s, now_s, settings.month_s)) +
                            " months of readings (a mobile AP?)"
                      : "blocked as moved until " + Seconds(state.block_last_s + settings.block_s) +
                            " (Unix s), block " + std::to_string(state.block_count) +
                            "; readings meanwhile are not used";
    } else {
      double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
      double min_y = min_x, max_y = -min_x;
      for (std::size_t k : b.rows) {
        const Measurement& m = measurements[k];
        if (result.keep[k] == 0 || !IsUsableMeasurement(m)) continue;
        min_x = std::min(min_x, m.x_m);
        max_x = std::max(max_x, m.x_m);
        min_y = std::min(min_y, m.y_m);
        max_y = std::max(max_y, m.y_m);
      }
      const double spread_m = max_x >= min_x ? std::hypot(max_x - min_x, max_y - min_y) : 0.0;
      if (!(spread_m > settings.max_distance_m)) continue;  // one fixed AP: nothing to do
      ++state.block_count;
      if (state.block_count == 1) state.block_first_s = now_s;
      state.block_last_s = now_s;
      ++result.new_blocks;
      why = "moved: its readings span " + std::to_string(std::llround(spread_m)) + " m (> " +
            std::to_string(std::llround(settings.max_distance_m)) +
            " m for one fixed AP); blocked until " + Seconds(now_s + settings.block_s) +
            " (Unix s), block " + std::to_string(state.block_count);
    }
    // Blocked: everything stored so far is forgotten; the AP has no position.
    for (std::size_t k : b.rows) result.keep[k] = 0;
    state.forget_through_batch = std::max(state.forget_through_batch, b.newest_batch);
    result.blocks.push_back(state);
    ApResult& row = result.blocked.emplace_back();
    row.bssid = bssid;
    row.ssid = measurements[b.rows.back()].ssid;
    row.flags = kFlagMoved | kFlagNoEstimate;
    row.note = why;
  }
  return result;
}

}  // namespace apmap::locate
