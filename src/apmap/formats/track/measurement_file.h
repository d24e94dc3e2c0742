// The measurement file: thesis §10.1.1 measurement vectors m_k = (I_k, R_k, x_k, y_k, e_k), one
// row per (scan, AP), the input of the AP-localisation engine. CSV (RFC 4180 quoting):
//
//   t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device
//   1574155838.741,04:40:a9:a1:89:c0,JOY CITY,5745,-49,194.5,132.4,0.8,4,OPPO PBCM10
//   1574155838.741,04:40:a9:a1:89:c1,,5745,-48,194.5,132.4,0.8,4,OPPO PBCM10
//   1574155840.212,04:40:a9:a1:6b:73,"Cafe ""Zum Hafen"", 2nd",2412,-71,190.1,130.0,1.2,,
//
// t_s: s (Unix epoch when the log had it, else since log start); bssid: a 48-bit MAC, read in
// either case with ':' or '-' and normalised to lower-case ':' form (mac_address.h) — a
// malformed one is an error, since a typo would silently create a phantom AP; ssid: any text,
// empty for hidden networks; freq_mhz: MHz, empty = unknown (0); rssi_dbm: dBm; x_m, y_m: the
// local frame, m; e_m: estimated position error ≥ 0, m (§8.4); floor: integer, empty = unknown;
// device: free text, may be empty.
//
// Reading matches columns by name (header names trimmed): t_s, bssid, rssi_dbm, x_m, y_m and e_m
// are required; ssid, freq_mhz, floor and device are optional (a missing column reads as empty);
// any other column is ignored. Blank lines are skipped (counted as "blank line"). Everything else
// that is wrong is a ParseError "file:line: column: reason": a row whose field count differs from
// the header's, a non-numeric, NaN or infinite number, e_m < 0, freq_mhz < 0, a non-integer floor,
// a malformed BSSID or quote. An empty file is an error; a header without rows gives no
// measurements. Rows need not be in time order (several phones may share one file).
#pragma once

#include <filesystem>
#include <functional>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {

inline constexpr std::string_view kMeasurementHeader =
    "t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device";

class CsvHeader;
class LineReader;

// The columns of a measurement CSV header (kAbsentColumn: an optional column not given).
inline constexpr std::size_t kAbsentColumn = static_cast<std::size_t>(-1);
struct MeasurementColumns {
  std::size_t t_s, bssid, rssi_dbm, x_m, y_m, e_m;  // required
  std::size_t ssid, freq_mhz, floor, device;        // optional
  std::size_t count;                                // fields per row
};
// Throws ParseError (through reader) when a required column is missing.
MeasurementColumns FindMeasurementColumns(const CsvHeader& header, const LineReader& reader);

// One data row (fields as split from the line, fields.size() == c.count) into m. Returns why
// the row is not a measurement ("x_m: not a finite number: 'abc'"), or empty. The one set of
// row rules: the file reader fails with file:line, the server's CSV body rejects the line.
std::string ParseMeasurementRow(const std::vector<std::string_view>& fields,
                                const MeasurementColumns& c, Measurement& m);

// Reads one measurement file row by row, handing each measurement to sink (so a caller can
// group or reduce millions of rows without holding them twice); name is used in messages.
void ForEachMeasurement(std::istream& in, const std::string& name, ParseReport* report,
                        const std::function<void(Measurement&&)>& sink);

// Reads one measurement file; name is used in messages. When report is given, it receives the
// line and record counts and what was skipped. Reading several files as one input is the
// caller's loop (append the vectors).
std::vector<Measurement> ReadMeasurements(std::istream& in, const std::string& name,
                                          ParseReport* report = nullptr);
std::vector<Measurement> ReadMeasurements(const std::filesystem::path& path,
                                          ParseReport* report = nullptr);

// Writes kMeasurementHeader and one row per measurement (numbers in shortest round-trip form,
// ssid and device quoted when needed), so reading the output gives back the same measurements.
void WriteMeasurements(std::ostream& out, const std::vector<Measurement>& measurements);
void WriteMeasurements(const std::filesystem::path& path,
                       const std::vector<Measurement>& measurements);

}  // namespace apmap::formats
