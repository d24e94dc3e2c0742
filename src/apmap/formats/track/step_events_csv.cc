#include "apmap/formats/track/step_events_csv.h"

#include <fmt/format.h>

#include <cstdint>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {

void WriteStepEventsCsv(std::ostream& out, const std::vector<StepEventRow>& steps) {
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "{}\n", kStepEventsHeader);
  for (const StepEventRow& step : steps) {
    fmt::format_to(std::back_inserter(buffer), "{},{}\n", step.t_s, step.index);
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

void WriteStepEventsCsv(const std::filesystem::path& path, const std::vector<StepEventRow>& steps) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteStepEventsCsv(out, steps); });
}

std::vector<StepEventRow> ReadStepEventsCsv(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  if (!reader.Next(line)) throw ParseError(name, 0, "empty file");
  SplitFields(line, ',', fields);
  const CsvHeader header(fields, reader);
  const std::size_t t = header.Require("t_s", reader);
  const std::size_t index = header.Require("index", reader);
  std::vector<StepEventRow> steps;
  while (reader.Next(line)) {
    if (Trim(line).empty()) continue;
    SplitFields(line, ',', fields);
    if (fields.size() != header.size()) {
      reader.Fail("expected " + std::to_string(header.size()) + " fields as in the header, found " +
                  std::to_string(fields.size()));
    }
    StepEventRow step;
    if (!ParseDouble(fields[t], step.t_s)) {
      reader.Fail("t_s: not a finite number: " + QuoteForMessage(fields[t]));
    }
    std::int64_t value = 0;
    if (!ParseInt64(fields[index], value) || value < 0) {
      reader.Fail("index: not a sample index (integer >= 0): " + QuoteForMessage(fields[index]));
    }
    step.index = static_cast<std::size_t>(value);
    steps.push_back(step);
  }
  return steps;
}

std::vector<StepEventRow> ReadStepEventsCsv(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadStepEventsCsv(in, path.string());
}

}  // namespace apmap::formats
