// Data hygiene for AP localisation: which measurements are usable and what is suspicious about
// an AP. Nothing is dropped silently: unusable measurements are counted, suspicious APs are
// estimated anyway and carry flags (written to the `flags` column of aps.csv).
//   nomap       SSID ends in "_nomap" (the owner's opt-out, honoured by Google/Mozilla): the AP
//               is not located at all (counted in the summary).
//   bad_rssi    some of its measurements had RSSI ≥ 0 dBm or non-finite values (removed).
//   few_scans   heard in fewer than min_scans distinct scans.
//   spread      its positions span more than max_spread_m (bbox diagonal): a moved AP or a
//               mobile hotspot cannot be one fixed transmitter (indoor WiFi range ≲ 100 m).
//   local_mac   locally administered BSSID (bit 1 of the first octet): often a randomised or
//               virtual MAC that can move or change.
//   multi_floor heard on several floors; estimated on the floor where heard strongest.
//   fallback    the method could not give a trustworthy estimate; a simpler one was used.
//   no_estimate nothing usable remained (no position written).
//   merged      one physical AP with other BSSIDs (dual_band.h): they share one position,
//               each keeps its own C and n; the note names the others.
//   outvoted    the readings of a contributor whose own estimate disagreed with everyone
//               else's were left out (contributor_consensus.h; set by the server's worker).
//   moved       blocked as moved: its readings spread too far for one fixed AP; no position
//               until it is re-admitted (moved_ap.h; set by the server's worker).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "apmap/core/local_frame.h"
#include "apmap/core/measurement.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

enum ApFlag : std::uint32_t {
  kFlagBadRssi = 1u << 0,
  kFlagFewScans = 1u << 1,
  kFlagSpread = 1u << 2,
  kFlagLocalMac = 1u << 3,
  kFlagMultiFloor = 1u << 4,
  kFlagFallback = 1u << 5,
  kFlagNoEstimate = 1u << 6,
  kFlagMerged = 1u << 7,
  kFlagOutvoted = 1u << 8,
  kFlagMoved = 1u << 9,
};

struct HygieneSettings {
  int min_scans = 3;            // distinct scans (t_s, device) below which few_scans is set
  double max_spread_m = 250.0;  // bbox diagonal above which spread is set, m
  bool skip_nomap = true;
};

bool IsNomapSsid(std::string_view ssid);
// True for a BSSID "xx:…" whose first octet has the locally administered bit (0x02) set.
bool IsLocallyAdministered(std::string_view bssid);
// A measurement the estimators can use: finite values within the site extent, RSSI < 0 dBm.
bool IsUsableMeasurement(const Measurement& m);
// Flags of one AP from its (usable) readings; scans are the distinct (t_s, device) pairs.
std::uint32_t HygieneFlags(std::span<const Reading> readings, std::string_view bssid,
                           const HygieneSettings& settings);
std::uint32_t HygieneFlags(std::span<const Measurement> measurements, std::string_view bssid,
                           const HygieneSettings& settings);  // converted (reading.h)
// "few_scans|spread"; empty for no flags.
std::string FlagsToString(std::uint32_t flags);
// Inverse of FlagsToString (unknown names are ignored).
std::uint32_t FlagsFromString(std::string_view text);

}  // namespace apmap::locate
