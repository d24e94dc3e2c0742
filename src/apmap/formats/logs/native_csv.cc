#include "apmap/formats/logs/native_csv.h"

#include <fmt/format.h>

#include <array>
#include <vector>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

// Parses field as a finite double or fails at the reader's line naming the column.
double RequireDouble(const LineReader& reader, std::string_view field, const char* column) {
  double value = 0.0;
  if (!ParseDouble(field, value)) {
    reader.Fail(std::string(column) + ": not a finite number: " + QuoteForMessage(field));
  }
  return value;
}

}  // namespace

SensorLog ReadNativeCsv(std::istream& in, const std::string& name) {
  SensorLog log;
  log.source = name;
  log.format = LogFormat::kNativeCsv;
  LineReader reader(in, name);
  std::string_view line;
  bool has_line = reader.Next(line);
  while (has_line && Trim(line).empty()) has_line = reader.Next(line);  // leading blank lines
  if (!has_line) throw ParseError(name, 0, "empty file");
  if (Trim(line) != kNativeCsvHeader) {
    reader.Fail("expected the header '" + std::string(kNativeCsvHeader) + "', found " +
                QuoteForMessage(line));
  }
  std::vector<std::string_view> fields;
  while (reader.Next(line)) {
    if (Trim(line).empty()) {
      log.report.Skip("blank line");
      continue;
    }
    SplitFields(line, ',', fields);
    if (fields.size() != 5) {
      reader.Fail("expected 5 fields (t_s,sensor,x,y,z), found " + std::to_string(fields.size()));
    }
    const std::string_view sensor = Trim(fields[1]);
    std::vector<Vec3Sample>* stream = nullptr;
    if (sensor == "accel") {
      stream = &log.accel;
    } else if (sensor == "gyro") {
      stream = &log.gyro;
    } else if (sensor == "mag") {
      stream = &log.mag;
    } else {
      log.report.Skip("unknown sensor " + QuoteForMessage(sensor));
      continue;
    }
    Vec3Sample sample;
    sample.t_s = RequireDouble(reader, fields[0], "t_s");
    sample.value.x() = RequireDouble(reader, fields[2], "x");
    sample.value.y() = RequireDouble(reader, fields[3], "y");
    sample.value.z() = RequireDouble(reader, fields[4], "z");
    if (detail::AppendInTimeOrder(*stream, sample, sensor, log.report, name,
                                  reader.line_number())) {
      ++log.report.records;
    }
  }
  log.report.lines = reader.line_number();
  detail::RequireSamples(log);
  return log;
}

SensorLog ReadNativeCsv(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadNativeCsv(in, path.string());
}

void WriteNativeCsv(std::ostream& out, const SensorLog& log) {
  constexpr std::array<const char*, 3> kNames = {"accel", "gyro", "mag"};
  const std::array<const std::vector<Vec3Sample>*, 3> streams = {&log.accel, &log.gyro, &log.mag};
  std::array<std::size_t, 3> next = {0, 0, 0};
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "{}\n", kNativeCsvHeader);
  constexpr std::size_t kNone = 3;
  while (true) {
    // The stream whose next sample is earliest; ties go to the lower index (accel first).
    std::size_t best = kNone;
    double best_t_s = 0.0;
    for (std::size_t s = 0; s < 3; ++s) {
      if (next[s] >= streams[s]->size()) continue;
      const double t_s = (*streams[s])[next[s]].t_s;
      if (best == kNone || t_s < best_t_s) {
        best = s;
        best_t_s = t_s;
      }
    }
    if (best == kNone) break;
    const Vec3Sample& sample = (*streams[best])[next[best]++];
    fmt::format_to(std::back_inserter(buffer), "{},{},{},{},{}\n", sample.t_s, kNames[best],
                   sample.value.x(), sample.value.y(), sample.value.z());
    if (buffer.size() > (1u << 16)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

void WriteNativeCsv(const std::filesystem::path& path, const SensorLog& log) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteNativeCsv(out, log); });
}

}  // namespace apmap::formats
