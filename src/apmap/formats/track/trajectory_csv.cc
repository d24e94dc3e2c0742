#include "apmap/formats/track/trajectory_csv.h"

#include <fmt/format.h>

#include <cstdint>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {

void WriteTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows) {
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "{}\n", kTrajectoryHeader);
  for (const TrajectoryRow& row : rows) {
    fmt::format_to(std::back_inserter(buffer), "{},{},{},{},{},{}\n", row.t_s, row.x_m, row.y_m,
                   row.heading_rad, row.e_m, row.steps);
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

void WriteTrajectoryCsv(const std::filesystem::path& path, const std::vector<TrajectoryRow>& rows) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteTrajectoryCsv(out, rows); });
}

std::vector<TrajectoryRow> ReadTrajectoryCsv(std::istream& in, const std::string& name,
                                             ParseReport* report) {
  ParseReport local_report;
  ParseReport& r = report != nullptr ? *report : local_report;
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  if (!reader.Next(line)) throw ParseError(name, 0, "empty file");
  SplitFields(line, ',', fields);
  const CsvHeader header(fields, reader);
  const std::size_t t = header.Require("t_s", reader), x = header.Require("x_m", reader),
                    y = header.Require("y_m", reader),
                    heading = header.Require("heading_rad", reader),
                    e = header.Require("e_m", reader), steps = header.Require("steps", reader);
  const auto number = [&](std::size_t column, const char* what) {
    double value = 0.0;
    if (!ParseDouble(fields[column], value)) {
      reader.Fail(std::string(what) + ": not a finite number: " + QuoteForMessage(fields[column]));
    }
    return value;
  };
  std::vector<TrajectoryRow> rows;
  while (reader.Next(line)) {
    if (Trim(line).empty()) {
      r.Skip("blank line");
      continue;
    }
    SplitFields(line, ',', fields);
    if (fields.size() != header.size()) {
      reader.Fail("expected " + std::to_string(header.size()) + " fields as in the header, found " +
                  std::to_string(fields.size()));
    }
    TrajectoryRow row;
    row.t_s = number(t, "t_s");
    row.x_m = number(x, "x_m");
    row.y_m = number(y, "y_m");
    row.heading_rad = number(heading, "heading_rad");
    row.e_m = number(e, "e_m");
    if (row.e_m < 0.0) reader.Fail("e_m: negative position error " + QuoteForMessage(fields[e]));
    std::int64_t count = 0;
    if (!ParseInt64(fields[steps], count) || count < 0) {
      reader.Fail("steps: not a step count (integer >= 0): " + QuoteForMessage(fields[steps]));
    }
    row.steps = static_cast<long>(count);
    rows.push_back(row);
    ++r.records;
  }
  r.lines += reader.line_number();
  return rows;
}

std::vector<TrajectoryRow> ReadTrajectoryCsv(const std::filesystem::path& path,
                                             ParseReport* report) {
  std::ifstream in = OpenForReading(path);
  return ReadTrajectoryCsv(in, path.string(), report);
}

}  // namespace apmap::formats
