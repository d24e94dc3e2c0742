// AP-localisation files: the truth file (known AP positions) and the estimate file aps.csv
// written by `apmap locate` and read back by `apmap eval-aps`.
//
// Truth file (CSV, columns matched by name; floor optional and may be empty):
//   bssid,x_m,y_m,floor
//   00:1a:1e:00:10:01,104,72.5,
// Estimates (aps.csv), exactly this header; empty fields for unknown values (no position,
// no A for a baseline, no fitted path loss):
//   bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags,c_dbm,n
//   00:1a:1e:00:10:01,office,,103.5,72,joint,12.25,30.5,3.116,812,,-38.5,2.9
// flags: '|'-separated names from apmap/locate/hygiene.h ("few_scans|local_mac"); c_dbm, n:
// the fitted log-distance parameters (dBm, exponent) the AP map of `apmap position` uses.
// Reading matches columns by name and needs only bssid, x_m, y_m (files written before
// c_dbm and n existed read with them unknown).
// Errors: ParseError "file:line: column: reason" for a missing column, a malformed BSSID or
// number (NaN and infinity included), a duplicate BSSID, or an empty file.
#pragma once

#include <cmath>
#include <filesystem>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/no_value.h"

namespace apmap::formats {

inline constexpr std::string_view kApTruthHeader = "bssid,x_m,y_m,floor";
inline constexpr std::string_view kApEstimateHeader =
    "bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags,c_dbm,n";

struct ApTruth {
  std::string bssid;  // normalised lower-case ':' form
  double x_m = 0.0, y_m = 0.0;
  int floor = 0;
  bool has_floor = false;
};

// One row of aps.csv; NaN stands for an empty field.
struct ApRecord {
  std::string bssid, ssid;
  int floor = 0;
  bool has_floor = false;
  double x_m = kNoValue, y_m = kNoValue;
  std::string method;
  double a_m2 = kNoValue, area95_m2 = kNoValue, r95_m = kNoValue;
  std::size_t n_meas = 0;
  std::string flags;
  double c_dbm = kNoValue, n = kNoValue;  // fitted path loss (joint, field)
  // Not in the CSV; in --json and GeoJSON properties.
  std::string note;  // why a fallback, which BSSIDs were merged

  bool has_position() const { return std::isfinite(x_m) && std::isfinite(y_m); }
};

std::vector<ApTruth> ReadApTruth(std::istream& in, const std::string& name);
std::vector<ApTruth> ReadApTruth(const std::filesystem::path& path);
void WriteApTruth(std::ostream& out, const std::vector<ApTruth>& truth);
void WriteApTruth(const std::filesystem::path& path, const std::vector<ApTruth>& truth);

std::vector<ApRecord> ReadApEstimates(std::istream& in, const std::string& name);
std::vector<ApRecord> ReadApEstimates(const std::filesystem::path& path);
void WriteApEstimates(std::ostream& out, const std::vector<ApRecord>& records);
void WriteApEstimates(const std::filesystem::path& path, const std::vector<ApRecord>& records);

}  // namespace apmap::formats
