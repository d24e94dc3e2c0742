#include "apmap/locate/reading.h"

#include <bit>
#include <limits>
#include <stdexcept>

namespace apmap::locate {
namespace {

std::uint32_t NextIndex(std::size_t size) {
  if (size >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("locate: more than 2^32 - 1 distinct devices or floor/frequencies");
  }
  return static_cast<std::uint32_t>(size);
}

}  // namespace

Reading ReadingTables::ToReading(const Measurement& m) {
  Reading r{m.t_s, m.rssi_dbm, m.x_m, m.y_m, m.e_m, 0, 0};
  if (auto it = device_index_.find(m.device); it != device_index_.end()) {
    r.device = it->second;
  } else {
    r.device = NextIndex(devices_.size());
    devices_.push_back(m.device);
    device_index_.emplace(m.device, r.device);
  }
  const auto key = std::make_tuple(m.has_floor ? m.floor : 0, m.has_floor,
                                   std::bit_cast<std::uint64_t>(m.freq_mhz));
  if (auto it = floor_band_index_.find(key); it != floor_band_index_.end()) {
    r.floor_band = it->second;
  } else {
    r.floor_band = NextIndex(floor_bands_.size());
    floor_bands_.push_back({m.has_floor ? m.floor : 0, m.has_floor, m.freq_mhz});
    floor_band_index_.emplace(key, r.floor_band);
  }
  return r;
}

std::vector<Reading> ToReadings(std::span<const Measurement> measurements) {
  ReadingTables tables;
  std::vector<Reading> out;
  out.reserve(measurements.size());
  for (const Measurement& m : measurements) out.push_back(tables.ToReading(m));
  return out;
}

}  // namespace apmap::locate
