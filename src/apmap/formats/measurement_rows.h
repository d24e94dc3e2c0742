// Measurement rows submitted to the server (issue 11): the measurement file of
// measurement_file.h as a request body (CSV), or the same rows as JSON, read row by row so that
// a bad row is rejected with its line and reason while the others are kept.
//
// CSV: the header and rows of measurement_file.h, same rules per row. A row is rejected (with
// "line N: reason", N the physical line of the body, the header being line 1) for what makes
// ReadMeasurements fail on it — wrong field count, malformed quoting, a non-finite number, a
// malformed BSSID, e_m < 0, freq_mhz < 0, a non-integer floor — and also for a row the AP
// estimators could not use (locate/hygiene.h IsUsableMeasurement: |x|, |y|, e beyond 100 km,
// RSSI ≥ 0 dBm) and for an SSID or device longer than kMaxTextBytes. Blank lines are skipped.
//
// JSON: either an array of row objects or {"measurements": [ ... ]}; a row object has the CSV
// column names as keys: t_s, bssid, rssi_dbm, x_m, y_m, e_m (required; numbers, bssid a string),
// ssid, device (strings), freq_mhz (number), floor (integer; null or absent = unknown); other
// keys are ignored. Its "line" is the row's 1-based index in the array.
//
// What spoils the whole body — empty, not UTF-8-safe text of the header, a missing required
// column, a line longer than 1 MiB, JSON that does not parse or is not an array of rows —
// throws ParseError (the server answers 400 with its message).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/formats/parse_error.h"

namespace apmap::formats {

inline constexpr std::size_t kMaxTextBytes = 256;  // ssid (802.11: ≤ 32 bytes) and device

struct RowError {
  std::size_t line = 0;
  std::string reason;
};

struct MeasurementRows {
  std::vector<Measurement> accepted;
  std::size_t rejected = 0;
  std::vector<RowError> errors;  // the first kMaxRowErrors rejections (rejected counts all)
  static constexpr std::size_t kMaxRowErrors = 100;
};

MeasurementRows ReadMeasurementCsvRows(std::string_view body, const std::string& name);
MeasurementRows ReadMeasurementJsonRows(std::string_view body, const std::string& name);

}  // namespace apmap::formats
