#include "apmap/formats/track/measurement_file.h"

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <optional>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/mac_address.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

constexpr std::size_t kAbsent = std::numeric_limits<std::size_t>::max();

struct Columns {
  std::size_t t_s, bssid, rssi_dbm, x_m, y_m, e_m;  // required
  std::size_t ssid, freq_mhz, floor, device;        // optional: kAbsent when missing
  std::size_t count;
};

Columns FindColumns(const CsvHeader& header, const LineReader& reader) {
  const auto optional = [&](std::string_view name) { return header.Find(name).value_or(kAbsent); };
  Columns c{};
  c.t_s = header.Require("t_s", reader);
  c.bssid = header.Require("bssid", reader);
  c.rssi_dbm = header.Require("rssi_dbm", reader);
  c.x_m = header.Require("x_m", reader);
  c.y_m = header.Require("y_m", reader);
  c.e_m = header.Require("e_m", reader);
  c.ssid = optional("ssid");
  c.freq_mhz = optional("freq_mhz");
  c.floor = optional("floor");
  c.device = optional("device");
  c.count = header.size();
  return c;
}

double RequireNumber(const LineReader& reader, const std::vector<std::string_view>& fields,
                     std::size_t column, const char* name) {
  double value = 0.0;
  if (!ParseDouble(fields[column], value)) {
    reader.Fail(std::string(name) + ": not a finite number: " + QuoteForMessage(fields[column]));
  }
  return value;
}

std::string_view OptionalField(const std::vector<std::string_view>& fields, std::size_t column) {
  return column == kAbsent ? std::string_view() : fields[column];
}

}  // namespace

std::vector<Measurement> ReadMeasurements(std::istream& in, const std::string& name,
                                          ParseReport* report) {
  ParseReport local_report;
  ParseReport& r = report != nullptr ? *report : local_report;
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::string scratch;
  if (!reader.Next(line))
    throw ParseError(name, 0,
                     "empty file (expected the header '" + std::string(kMeasurementHeader) + "')");
  if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed quoting in the header");
  const CsvHeader header(fields, reader);
  const Columns columns = FindColumns(header, reader);

  std::vector<Measurement> measurements;
  while (reader.Next(line)) {
    if (Trim(line).empty()) {
      r.Skip("blank line");
      continue;
    }
    if (!SplitCsvFields(line, fields, scratch)) {
      reader.Fail("malformed quoting (RFC 4180: a quoted field ends at a lone '\"' before ',')");
    }
    if (fields.size() != columns.count) {
      reader.Fail("expected " + std::to_string(columns.count) + " fields as in the header, found " +
                  std::to_string(fields.size()) +
                  (fields.size() > columns.count ? " (an unquoted ',' in an SSID?)" : ""));
    }
    Measurement& m = measurements.emplace_back();
    m.t_s = RequireNumber(reader, fields, columns.t_s, "t_s");
    if (!NormalizeMac(fields[columns.bssid], m.bssid)) {
      reader.Fail("bssid: not a MAC address (xx:xx:xx:xx:xx:xx): " +
                  QuoteForMessage(fields[columns.bssid]));
    }
    m.rssi_dbm = RequireNumber(reader, fields, columns.rssi_dbm, "rssi_dbm");
    m.x_m = RequireNumber(reader, fields, columns.x_m, "x_m");
    m.y_m = RequireNumber(reader, fields, columns.y_m, "y_m");
    m.e_m = RequireNumber(reader, fields, columns.e_m, "e_m");
    if (m.e_m < 0.0)
      reader.Fail("e_m: negative position error " + QuoteForMessage(fields[columns.e_m]));
    m.ssid = OptionalField(fields, columns.ssid);
    if (const std::string_view freq = Trim(OptionalField(fields, columns.freq_mhz));
        !freq.empty()) {
      if (!ParseDouble(freq, m.freq_mhz) || m.freq_mhz < 0.0) {
        reader.Fail("freq_mhz: not a frequency ≥ 0 in MHz: " + QuoteForMessage(freq));
      }
    }
    if (const std::string_view floor = Trim(OptionalField(fields, columns.floor)); !floor.empty()) {
      std::int64_t value = 0;
      if (!ParseInt64(floor, value) || value < std::numeric_limits<int>::min() ||
          value > std::numeric_limits<int>::max()) {
        reader.Fail("floor: not an integer: " + QuoteForMessage(floor));
      }
      m.floor = static_cast<int>(value);
      m.has_floor = true;
    }
    m.device = OptionalField(fields, columns.device);
    ++r.records;
  }
  r.lines += reader.line_number();
  return measurements;
}

std::vector<Measurement> ReadMeasurements(const std::filesystem::path& path, ParseReport* report) {
  std::ifstream in = OpenForReading(path);
  return ReadMeasurements(in, path.string(), report);
}

void WriteMeasurements(std::ostream& out, const std::vector<Measurement>& measurements) {
  std::string buffer;
  buffer.reserve(1u << 17);
  buffer.append(kMeasurementHeader);
  buffer.push_back('\n');
  auto inserter = std::back_inserter(buffer);
  for (const Measurement& m : measurements) {
    fmt::format_to(inserter, "{},{},", m.t_s, m.bssid);
    AppendCsvField(m.ssid, buffer);
    buffer.push_back(',');
    if (m.freq_mhz != 0.0) fmt::format_to(inserter, "{}", m.freq_mhz);
    fmt::format_to(inserter, ",{},{},{},{},", m.rssi_dbm, m.x_m, m.y_m, m.e_m);
    if (m.has_floor) fmt::format_to(inserter, "{}", m.floor);
    buffer.push_back(',');
    AppendCsvField(m.device, buffer);
    buffer.push_back('\n');
    if (buffer.size() > (1u << 16)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

void WriteMeasurements(const std::filesystem::path& path,
                       const std::vector<Measurement>& measurements) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteMeasurements(out, measurements); });
}

}  // namespace apmap::formats
