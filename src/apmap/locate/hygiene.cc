#include "apmap/locate/hygiene.h"

#include <cmath>
#include <set>
#include <utility>

#include "apmap/locate/grid.h"

namespace apmap::locate {
namespace {
constexpr std::pair<ApFlag, const char*> kNames[] = {
    {kFlagBadRssi, "bad_rssi"},       {kFlagFewScans, "few_scans"},
    {kFlagSpread, "spread"},          {kFlagLocalMac, "local_mac"},
    {kFlagMultiFloor, "multi_floor"}, {kFlagFallback, "fallback"},
    {kFlagNoEstimate, "no_estimate"}, {kFlagMerged, "merged"},
    {kFlagOutvoted, "outvoted"},      {kFlagMoved, "moved"}};

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool IsNomapSsid(std::string_view ssid) {
  constexpr std::string_view kSuffix = "_nomap";
  return ssid.size() >= kSuffix.size() && ssid.substr(ssid.size() - kSuffix.size()) == kSuffix;
}

bool IsLocallyAdministered(std::string_view bssid) {
  if (bssid.size() < 2) return false;
  const int hi = HexDigit(bssid[0]), lo = HexDigit(bssid[1]);
  if (hi < 0 || lo < 0) return false;
  return (lo & 0x2) != 0;
}

bool IsUsableMeasurement(const Measurement& m) {
  const auto within = [](double v) { return std::abs(v) <= kMaxLocalCoordinateM; };
  return std::isfinite(m.rssi_dbm) && m.rssi_dbm < 0.0 && within(m.x_m) && within(m.y_m) &&
         within(m.e_m);
}

std::uint32_t HygieneFlags(std::span<const Reading> readings, std::string_view bssid,
                           const HygieneSettings& settings) {
  std::uint32_t flags = 0;
  std::set<std::pair<double, std::uint32_t>> scans;
  for (const Reading& r : readings) {
    scans.emplace(r.t_s, r.device);
    if (static_cast<int>(scans.size()) >= settings.min_scans) break;  // enough to know
  }
  if (static_cast<int>(scans.size()) < settings.min_scans) flags |= kFlagFewScans;
  if (!readings.empty()) {
    const Box box = BoundingBox(readings);
    if (std::hypot(box.max_x_m - box.min_x_m, box.max_y_m - box.min_y_m) > settings.max_spread_m) {
      flags |= kFlagSpread;
    }
  }
  if (IsLocallyAdministered(bssid)) flags |= kFlagLocalMac;
  return flags;
}

std::uint32_t HygieneFlags(std::span<const Measurement> measurements, std::string_view bssid,
                           const HygieneSettings& settings) {
  return HygieneFlags(ToReadings(measurements), bssid, settings);
}

std::string FlagsToString(std::uint32_t flags) {
  std::string out;
  for (const auto& [flag, name] : kNames) {
    if ((flags & flag) == 0) continue;
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

std::uint32_t FlagsFromString(std::string_view text) {
  std::uint32_t flags = 0;
  while (!text.empty()) {
    const std::size_t bar = text.find('|');
    const std::string_view name = text.substr(0, bar);
    for (const auto& [flag, n] : kNames) {
      if (name == n) flags |= flag;
    }
    if (bar == std::string_view::npos) break;
    text.remove_prefix(bar + 1);
  }
  return flags;
}

}  // namespace apmap::locate
