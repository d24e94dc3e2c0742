#include "apmap/formats/logs/log_reader.h"

#include <cstdint>
#include <sstream>
#include <vector>

#include "apmap/formats/logs/ms_ilc.h"
#include "apmap/formats/logs/native_csv.h"
#include "apmap/formats/logs/oxford_steps.h"
#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

bool IsDigits(std::string_view text) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

bool LooksLikeMsIlc(std::string_view line) {
  if (line.substr(0, 2) == "#\t") return true;
  const std::size_t tab = line.find('\t');
  return tab != std::string_view::npos && IsDigits(line.substr(0, tab)) &&
         line.substr(tab + 1, 5) == "TYPE_";
}

bool LooksLikeIpin(std::string_view line) {
  if (line.front() == '%') return true;
  const std::size_t semicolon = line.find(';');
  if (semicolon == std::string_view::npos || semicolon == 0 || semicolon > 8) return false;
  for (const char c : line.substr(0, semicolon)) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return false;
  }
  return true;
}

bool LooksLikeOxford(std::string_view line) {
  std::vector<std::string_view> fields;
  SplitFields(line, ',', fields);
  if (fields.size() != 7) return false;
  std::int64_t integer = 0;
  double number = 0.0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const bool ok =
        (i >= 1 && i <= 3) ? ParseDouble(fields[i], number) : ParseInt64(fields[i], integer);
    if (!ok) return false;
  }
  return true;
}

bool LooksLikeMeasurementFile(std::string_view line) {
  return line.find("bssid") != std::string_view::npos &&
         line.find("rssi_dbm") != std::string_view::npos;
}

// Reads up to the first non-blank line of in (with LineReader's limits) and restores the stream
// position; for a stream that cannot seek (a pipe), the whole input is buffered in spill and its
// stream returned.
std::istream& PeekFirstLine(std::istream& in, const std::string& name, std::string& first_line,
                            std::size_t& line_number, std::istringstream& spill) {
  std::istream* source = &in;
  const std::streampos start = in.tellg();
  if (start == std::streampos(-1)) {
    std::ostringstream all;
    all << in.rdbuf();
    spill.str(all.str());
    source = &spill;
  }
  line_number = 0;
  first_line.clear();
  {
    LineReader reader(*source, name);
    std::string_view view;
    while (reader.Next(view)) {
      if (!Trim(view).empty()) {
        first_line = view;
        break;
      }
    }
    line_number = reader.line_number();
  }
  source->clear();
  if (source == &spill) {
    spill.seekg(0);
  } else {
    in.seekg(start);
  }
  return *source;
}

}  // namespace

std::optional<LogFormat> DetectLogFormat(std::string_view first_line) {
  first_line = Trim(first_line);
  if (first_line.empty()) return std::nullopt;
  if (first_line == "t_s,sensor,x,y,z") return LogFormat::kNativeCsv;
  if (LooksLikeMsIlc(first_line)) return LogFormat::kMsIlc;
  if (LooksLikeIpin(first_line)) return LogFormat::kIpin;
  if (LooksLikeOxford(first_line)) return LogFormat::kOxfordSteps;
  return std::nullopt;
}

SensorLog ReadSensorLog(std::istream& in, const std::string& name, const ReadLogOptions& options) {
  std::string first_line;
  std::size_t line_number = 0;
  std::istringstream spill;
  std::istream& source = PeekFirstLine(in, name, first_line, line_number, spill);
  if (first_line.empty()) throw ParseError(name, 0, "empty file");
  const std::optional<LogFormat> format = DetectLogFormat(first_line);
  if (!format) {
    if (LooksLikeMeasurementFile(first_line)) {
      throw ParseError(name, line_number,
                       "this is a measurement file (t_s,bssid,...,rssi_dbm,...), not a sensor "
                       "log: read it with ReadMeasurements (apmap locate)");
    }
    throw ParseError(name, line_number,
                     "unknown log format: " + QuoteForMessage(first_line) +
                         " matches none of ms-ilc ('#\\t' header or '<ms>\\tTYPE_...'), ipin "
                         "('%' comment or 'TAG;...'), oxford-steps (t_ns,ax,ay,az,3 counts), "
                         "native-csv (header 't_s,sensor,x,y,z')");
  }
  switch (*format) {
    case LogFormat::kMsIlc:
      return ReadMsIlc(source, name);
    case LogFormat::kIpin:
      return ReadIpin(source, name, options.ipin);
    case LogFormat::kOxfordSteps:
      return ReadOxfordSteps(source, name);
    case LogFormat::kNativeCsv:
      return ReadNativeCsv(source, name);
  }
  throw ParseError(name, 0, "unknown log format");
}

SensorLog ReadSensorLog(const std::filesystem::path& path, const ReadLogOptions& options) {
  std::ifstream in = OpenForReading(path);
  return ReadSensorLog(in, path.string(), options);
}

}  // namespace apmap::formats
