#include "apmap/formats/track/measurement_file.h"

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <system_error>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/mac_address.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

std::string_view OptionalField(const std::vector<std::string_view>& fields, std::size_t column) {
  return column == kAbsentColumn ? std::string_view() : fields[column];
}

}  // namespace

MeasurementColumns FindMeasurementColumns(const CsvHeader& header, const LineReader& reader) {
  const auto optional = [&](std::string_view name) {
    return header.Find(name).value_or(kAbsentColumn);
  };
  MeasurementColumns c{};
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

std::string ParseMeasurementRow(const std::vector<std::string_view>& f, const MeasurementColumns& c,
                                Measurement& m) {
  const auto number = [&](std::size_t col, const char* name, double& out) -> std::string {
    if (!ParseDouble(f[col], out)) {
      return std::string(name) + ": not a finite number: " + QuoteForMessage(f[col]);
    }
    return {};
  };
  std::string e;
  if (!(e = number(c.t_s, "t_s", m.t_s)).empty()) return e;
  if (!NormalizeMac(f[c.bssid], m.bssid)) {
    return "bssid: not a MAC address (xx:xx:xx:xx:xx:xx): " + QuoteForMessage(f[c.bssid]);
  }
  if (!(e = number(c.rssi_dbm, "rssi_dbm", m.rssi_dbm)).empty()) return e;
  if (!(e = number(c.x_m, "x_m", m.x_m)).empty()) return e;
  if (!(e = number(c.y_m, "y_m", m.y_m)).empty()) return e;
  if (!(e = number(c.e_m, "e_m", m.e_m)).empty()) return e;
  if (m.e_m < 0.0) return "e_m: negative position error " + QuoteForMessage(f[c.e_m]);
  m.ssid = OptionalField(f, c.ssid);
  if (const std::string_view freq = Trim(OptionalField(f, c.freq_mhz)); !freq.empty()) {
    if (!ParseDouble(freq, m.freq_mhz) || m.freq_mhz < 0.0) {
      return "freq_mhz: not a frequency ≥ 0 in MHz: " + QuoteForMessage(freq);
    }
  }
  if (const std::string_view floor = Trim(OptionalField(f, c.floor)); !floor.empty()) {
    std::int64_t value = 0;
    if (!ParseInt64(floor, value) || value < std::numeric_limits<int>::min() ||
        value > std::numeric_limits<int>::max()) {
      return "floor: not an integer: " + QuoteForMessage(floor);
    }
    m.floor = static_cast<int>(value);
    m.has_floor = true;
  }
  m.device = OptionalField(f, c.device);
  return {};
}

void ForEachMeasurement(std::istream& in, const std::string& name, ParseReport* report,
                        const std::function<void(Measurement&&)>& sink) {
  ParseReport local_report;
  ParseReport& r = report != nullptr ? *report : local_report;
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::string scratch;
  if (!reader.Next(line)) {
    throw ParseError(name, 0,
                     "empty file (expected the header '" + std::string(kMeasurementHeader) + "')");
  }
  if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed quoting in the header");
  const CsvHeader header(fields, reader);
  const MeasurementColumns columns = FindMeasurementColumns(header, reader);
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
    Measurement m;
    if (const std::string problem = ParseMeasurementRow(fields, columns, m); !problem.empty()) {
      reader.Fail(problem);
    }
    ++r.records;
    sink(std::move(m));
  }
  r.lines += reader.line_number();
}

namespace {

// Bytes from the read position to the end of a seekable stream (a file, a string); 0 for a pipe.
std::uint64_t RemainingBytes(std::istream& in) {
  const std::streampos here = in.tellg();
  if (here < 0) return 0;
  in.seekg(0, std::ios::end);
  const std::streampos end = in.tellg();
  in.clear();
  in.seekg(here);
  return end > here ? static_cast<std::uint64_t>(end - here) : 0;
}

}  // namespace

std::vector<Measurement> ReadMeasurements(std::istream& in, const std::string& name,
                                          ParseReport* report) {
  // Reserve once the first rows tell the mean row length: growing a vector of millions of
  // rows by doubling holds up to 2.5 copies at the last reallocation (and moves every row).
  const std::streampos start = in.tellg();
  const std::uint64_t size = RemainingBytes(in);
  std::vector<Measurement> measurements;
  constexpr std::size_t kSampleRows = 1000;
  ForEachMeasurement(in, name, report, [&](Measurement&& m) {
    measurements.push_back(std::move(m));
    if (measurements.size() == kSampleRows && size > 0) {
      const std::streamoff read = in.tellg() - start;
      if (read > 0) {
        const double rows = static_cast<double>(size) / static_cast<double>(read) *
                            static_cast<double>(kSampleRows);
        measurements.reserve(static_cast<std::size_t>(1.05 * rows) + kSampleRows);
      }
    }
  });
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
