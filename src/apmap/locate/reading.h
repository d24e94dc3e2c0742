// One reading as the locate layer holds it: a Measurement (core/measurement.h) without its
// strings. An AP can have millions of readings (issue 9: 10 M of one BSSID), so a row costs
// 48 bytes instead of Measurement's 152 plus the BSSID's heap block: the BSSID and SSID are
// kept once per AP (locate_jobs.h), the device name, floor and frequency once per distinct
// value in ReadingTables, the row holding their indices. The numbers the estimators use stay
// doubles, so every estimate is the same, bit for bit, as from the Measurements.
//
// The estimators take std::span<const Reading>; their std::span<const Measurement> overloads
// (for the server, the simulators and tests) convert with ToReadings and call them.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "apmap/core/measurement.h"

namespace apmap::locate {

struct Reading {
  double t_s = 0.0;       // as Measurement::t_s, s
  double rssi_dbm = 0.0;  // R_k, dBm
  double x_m = 0.0;       // x_k, local frame, m
  double y_m = 0.0;       // y_k, local frame, m
  double e_m = 0.0;       // e_k ≥ 0, m
  // The device that scanned, an index into ReadingTables' devices: readings of one scan share
  // (t_s, device) (hygiene.h counts scans by it).
  std::uint32_t device = 0;
  // Floor and frequency, an index into ReadingTables' floor bands (meaningless from ToReadings).
  std::uint32_t floor_band = 0;
};

// What a reading's floor_band index stands for.
struct FloorBand {
  int floor = 0;
  bool has_floor = false;
  double freq_mhz = 0.0;  // 0: unknown
};

// The distinct device names and (floor, frequency) pairs of one input, each stored once.
class ReadingTables {
 public:
  // m without its strings: its device, floor and frequency interned here (the BSSID and SSID
  // are the caller's to keep).
  Reading ToReading(const Measurement& m);

  const FloorBand& floor_band(std::uint32_t index) const { return floor_bands_[index]; }
  const std::string& device(std::uint32_t index) const { return devices_[index]; }
  std::size_t devices() const { return devices_.size(); }

 private:
  std::vector<std::string> devices_;
  std::map<std::string, std::uint32_t, std::less<>> device_index_;
  std::vector<FloorBand> floor_bands_;
  // Keyed by the frequency's bits, so that any double (even one the readers reject) is a key.
  std::map<std::tuple<int, bool, std::uint64_t>, std::uint32_t> floor_band_index_;
};

// Readings of measurements in the same order (their tables are not kept: the device indices
// still tell scans apart, floor_band is meaningless). For callers that hold Measurements.
std::vector<Reading> ToReadings(std::span<const Measurement> measurements);

}  // namespace apmap::locate
