#include "apmap/formats/ap_files.h"

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <set>

#include "apmap/formats/file_io.h"
#include "apmap/formats/mac_address.h"
#include "apmap/formats/parse_error.h"
#include "apmap/formats/text_fields.h"

namespace apmap::formats {
namespace {

constexpr std::size_t kAbsent = std::numeric_limits<std::size_t>::max();

// Reads the header and returns the reader positioned on the first row.
CsvHeader ReadHeader(LineReader& reader, std::vector<std::string_view>& fields,
                     std::string& scratch, std::string_view expected) {
  std::string_view line;
  if (!reader.Next(line)) {
    throw ParseError(reader.name(), 0,
                     "empty file (expected the header '" + std::string(expected) + "')");
  }
  if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed quoting in the header");
  std::vector<std::string_view> trimmed;
  for (std::string_view f : fields) trimmed.push_back(Trim(f));
  return CsvHeader(trimmed, reader);
}

bool NextRow(LineReader& reader, std::vector<std::string_view>& fields, std::string& scratch,
             std::size_t count) {
  std::string_view line;
  while (reader.Next(line)) {
    if (Trim(line).empty()) continue;
    if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed quoting");
    if (fields.size() != count) {
      reader.Fail("expected " + std::to_string(count) + " fields as in the header, found " +
                  std::to_string(fields.size()));
    }
    return true;
  }
  return false;
}

double Number(const LineReader& reader, std::string_view text, const char* column) {
  double value = 0.0;
  if (!ParseDouble(Trim(text), value)) {
    reader.Fail(std::string(column) + ": not a finite number: " + QuoteForMessage(text));
  }
  return value;
}

double OptionalNumber(const LineReader& reader, std::string_view text, const char* column) {
  return Trim(text).empty() ? kNoValue : Number(reader, text, column);
}

void Floor(const LineReader& reader, std::string_view text, int& floor, bool& has_floor) {
  text = Trim(text);
  if (text.empty()) return;
  std::int64_t value = 0;
  if (!ParseInt64(text, value) || value < std::numeric_limits<int>::min() ||
      value > std::numeric_limits<int>::max()) {
    reader.Fail("floor: not an integer: " + QuoteForMessage(text));
  }
  floor = static_cast<int>(value);
  has_floor = true;
}

std::string Bssid(const LineReader& reader, std::string_view text, std::set<std::string>& seen) {
  std::string out;
  if (!NormalizeMac(text, out)) {
    reader.Fail("bssid: not a MAC address (xx:xx:xx:xx:xx:xx): " + QuoteForMessage(text));
  }
  if (!seen.insert(out).second) reader.Fail("bssid: listed twice: " + out);
  return out;
}

void AppendNumber(std::string& buffer, double value) {
  if (std::isfinite(value)) fmt::format_to(std::back_inserter(buffer), "{}", value);
}

}  // namespace

std::vector<ApTruth> ReadApTruth(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  std::vector<std::string_view> fields;
  std::string scratch;
  const CsvHeader header = ReadHeader(reader, fields, scratch, kApTruthHeader);
  const std::size_t c_bssid = header.Require("bssid", reader);
  const std::size_t c_x = header.Require("x_m", reader);
  const std::size_t c_y = header.Require("y_m", reader);
  const std::size_t c_floor = header.Find("floor").value_or(kAbsent);
  std::vector<ApTruth> out;
  std::set<std::string> seen;
  while (NextRow(reader, fields, scratch, header.size())) {
    ApTruth t;
    t.bssid = Bssid(reader, fields[c_bssid], seen);
    t.x_m = Number(reader, fields[c_x], "x_m");
    t.y_m = Number(reader, fields[c_y], "y_m");
    if (c_floor != kAbsent) Floor(reader, fields[c_floor], t.floor, t.has_floor);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<ApTruth> ReadApTruth(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadApTruth(in, path.string());
}

void WriteApTruth(std::ostream& out, const std::vector<ApTruth>& truth) {
  std::string buffer(kApTruthHeader);
  buffer += '\n';
  for (const ApTruth& t : truth) {
    fmt::format_to(std::back_inserter(buffer), "{},{},{},", t.bssid, t.x_m, t.y_m);
    if (t.has_floor) fmt::format_to(std::back_inserter(buffer), "{}", t.floor);
    buffer += '\n';
  }
  out << buffer;
}

void WriteApTruth(const std::filesystem::path& path, const std::vector<ApTruth>& truth) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteApTruth(out, truth); });
}

std::vector<ApRecord> ReadApEstimates(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  std::vector<std::string_view> fields;
  std::string scratch;
  const CsvHeader header = ReadHeader(reader, fields, scratch, kApEstimateHeader);
  const std::size_t c_bssid = header.Require("bssid", reader);
  const std::size_t c_x = header.Require("x_m", reader);
  const std::size_t c_y = header.Require("y_m", reader);
  const auto opt = [&](std::string_view n) { return header.Find(n).value_or(kAbsent); };
  const std::size_t c_ssid = opt("ssid"), c_floor = opt("floor"), c_method = opt("method"),
                    c_a = opt("a_m2"), c_a95 = opt("area95_m2"), c_r95 = opt("r95_m"),
                    c_n = opt("n_meas"), c_flags = opt("flags"), c_c = opt("c_dbm"),
                    c_pl_n = opt("n");
  std::vector<ApRecord> out;
  std::set<std::string> seen;
  while (NextRow(reader, fields, scratch, header.size())) {
    ApRecord r;
    r.bssid = Bssid(reader, fields[c_bssid], seen);
    r.x_m = OptionalNumber(reader, fields[c_x], "x_m");
    r.y_m = OptionalNumber(reader, fields[c_y], "y_m");
    if (c_ssid != kAbsent) r.ssid = fields[c_ssid];
    if (c_floor != kAbsent) Floor(reader, fields[c_floor], r.floor, r.has_floor);
    if (c_method != kAbsent) r.method = Trim(fields[c_method]);
    if (c_a != kAbsent) r.a_m2 = OptionalNumber(reader, fields[c_a], "a_m2");
    if (c_a95 != kAbsent) r.area95_m2 = OptionalNumber(reader, fields[c_a95], "area95_m2");
    if (c_r95 != kAbsent) r.r95_m = OptionalNumber(reader, fields[c_r95], "r95_m");
    if (c_n != kAbsent && !Trim(fields[c_n]).empty()) {
      std::int64_t n = 0;
      if (!ParseInt64(Trim(fields[c_n]), n) || n < 0) {
        reader.Fail("n_meas: not a count: " + QuoteForMessage(fields[c_n]));
      }
      r.n_meas = static_cast<std::size_t>(n);
    }
    if (c_flags != kAbsent) r.flags = Trim(fields[c_flags]);
    if (c_c != kAbsent) r.c_dbm = OptionalNumber(reader, fields[c_c], "c_dbm");
    if (c_pl_n != kAbsent) r.n = OptionalNumber(reader, fields[c_pl_n], "n");
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<ApRecord> ReadApEstimates(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadApEstimates(in, path.string());
}

void WriteApEstimates(std::ostream& out, const std::vector<ApRecord>& records) {
  std::string buffer(kApEstimateHeader);
  buffer += '\n';
  for (const ApRecord& r : records) {
    buffer += r.bssid;
    buffer += ',';
    AppendCsvField(r.ssid, buffer);
    buffer += ',';
    if (r.has_floor) fmt::format_to(std::back_inserter(buffer), "{}", r.floor);
    buffer += ',';
    AppendNumber(buffer, r.x_m);
    buffer += ',';
    AppendNumber(buffer, r.y_m);
    buffer += ',';
    AppendCsvField(r.method, buffer);
    buffer += ',';
    AppendNumber(buffer, r.a_m2);
    buffer += ',';
    AppendNumber(buffer, r.area95_m2);
    buffer += ',';
    AppendNumber(buffer, r.r95_m);
    fmt::format_to(std::back_inserter(buffer), ",{},", r.n_meas);
    AppendCsvField(r.flags, buffer);
    buffer += ',';
    AppendNumber(buffer, r.c_dbm);
    buffer += ',';
    AppendNumber(buffer, r.n);
    buffer += '\n';
  }
  out << buffer;
}

void WriteApEstimates(const std::filesystem::path& path, const std::vector<ApRecord>& records) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteApEstimates(out, records); });
}

}  // namespace apmap::formats
