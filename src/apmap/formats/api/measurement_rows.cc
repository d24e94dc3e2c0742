#include "apmap/formats/api/measurement_rows.h"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "apmap/formats/text/mac_address.h"
#include "apmap/formats/text/text_fields.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/locate/hygiene.h"

namespace apmap::formats {
namespace {

using nlohmann::json;

void Reject(MeasurementRows& rows, std::size_t line, const std::string& reason) {
  ++rows.rejected;
  if (rows.errors.size() < MeasurementRows::kMaxRowErrors) {
    rows.errors.push_back({line, EscapeForMessage(reason)});
  }
}

// The checks beyond parsing, shared by both forms; empty when the row is fine.
std::string RowProblem(const Measurement& m) {
  if (m.ssid.size() > kMaxTextBytes) return "ssid: longer than 256 bytes";
  if (m.device.size() > kMaxTextBytes) return "device: longer than 256 bytes";
  if (!locate::IsUsableMeasurement(m)) {
    return "unusable: |x_m|, |y_m| or e_m beyond 100 km, or rssi_dbm >= 0";
  }
  return {};
}

}  // namespace

MeasurementRows ReadMeasurementCsvRows(std::string_view body, const std::string& name) {
  std::istringstream in{std::string(body)};
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::string scratch;
  if (!reader.Next(line)) {
    throw ParseError(name, 0, "empty body (expected the header 't_s,bssid,...')");
  }
  if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed quoting in the header");
  const CsvHeader header(fields, reader);
  const MeasurementColumns c = FindMeasurementColumns(header, reader);

  MeasurementRows rows;
  while (reader.Next(line)) {
    if (Trim(line).empty()) continue;
    const std::size_t n = reader.line_number();
    if (!SplitCsvFields(line, fields, scratch)) {
      Reject(rows, n,
             "malformed quoting (RFC 4180: a quoted field ends at a lone '\"' before ',')");
      continue;
    }
    if (fields.size() != c.count) {
      Reject(rows, n,
             "expected " + std::to_string(c.count) + " fields as in the header, found " +
                 std::to_string(fields.size()));
      continue;
    }
    Measurement m;
    std::string problem = ParseMeasurementRow(fields, c, m);
    if (problem.empty()) problem = RowProblem(m);
    if (!problem.empty()) {
      Reject(rows, n, problem);
      continue;
    }
    rows.accepted.push_back(std::move(m));
  }
  return rows;
}

namespace {

// Reads key of row as a finite number into out; returns the reason when it cannot.
std::string JsonNumber(const json& row, const char* key, bool required, double& out) {
  const auto it = row.find(key);
  if (it == row.end() || it->is_null()) {
    return required ? std::string(key) + ": missing" : std::string();
  }
  if (!it->is_number()) return std::string(key) + ": not a number";
  out = it->get<double>();
  if (!std::isfinite(out)) return std::string(key) + ": not a finite number";
  return {};
}

std::string JsonText(const json& row, const char* key, std::string& out) {
  const auto it = row.find(key);
  if (it == row.end() || it->is_null()) return {};
  if (!it->is_string()) return std::string(key) + ": not a string";
  out = it->get<std::string>();
  return {};
}

std::string ParseJsonRow(const json& row, Measurement& m) {
  if (!row.is_object()) return "not an object";
  std::string e;
  if (!(e = JsonNumber(row, "t_s", true, m.t_s)).empty()) return e;
  const auto b = row.find("bssid");
  if (b == row.end() || !b->is_string()) return "bssid: missing or not a string";
  if (!NormalizeMac(b->get_ref<const std::string&>(), m.bssid)) {
    return "bssid: not a MAC address (xx:xx:xx:xx:xx:xx): " +
           QuoteForMessage(b->get_ref<const std::string&>());
  }
  if (!(e = JsonNumber(row, "rssi_dbm", true, m.rssi_dbm)).empty()) return e;
  if (!(e = JsonNumber(row, "x_m", true, m.x_m)).empty()) return e;
  if (!(e = JsonNumber(row, "y_m", true, m.y_m)).empty()) return e;
  if (!(e = JsonNumber(row, "e_m", true, m.e_m)).empty()) return e;
  if (m.e_m < 0.0) return "e_m: negative position error";
  if (!(e = JsonNumber(row, "freq_mhz", false, m.freq_mhz)).empty()) return e;
  if (m.freq_mhz < 0.0) return "freq_mhz: not a frequency >= 0 in MHz";
  if (!(e = JsonText(row, "ssid", m.ssid)).empty()) return e;
  if (!(e = JsonText(row, "device", m.device)).empty()) return e;
  if (const auto f = row.find("floor"); f != row.end() && !f->is_null()) {
    if (!f->is_number_integer()) return "floor: not an integer";
    const std::int64_t v = f->get<std::int64_t>();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      return "floor: out of range";
    }
    m.floor = static_cast<int>(v);
    m.has_floor = true;
  }
  return RowProblem(m);
}

}  // namespace

MeasurementRows ReadMeasurementJsonRows(std::string_view body, const std::string& name) {
  json doc = json::parse(body.begin(), body.end(), nullptr, false);
  if (doc.is_discarded()) throw ParseError(name, 0, "not valid JSON");
  const json* rows_json = &doc;
  if (doc.is_object()) {
    const auto it = doc.find("measurements");
    if (it == doc.end()) throw ParseError(name, 0, "measurements: missing");
    rows_json = &*it;
  }
  if (!rows_json->is_array()) {
    throw ParseError(name, 0, "expected an array of rows or {\"measurements\": [...]}");
  }
  MeasurementRows rows;
  std::size_t index = 0;
  for (const json& row : *rows_json) {
    ++index;
    Measurement m;
    if (std::string problem = ParseJsonRow(row, m); !problem.empty()) {
      Reject(rows, index, problem);
      continue;
    }
    rows.accepted.push_back(std::move(m));
  }
  return rows;
}

}  // namespace apmap::formats
