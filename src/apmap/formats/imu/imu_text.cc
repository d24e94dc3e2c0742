#include "apmap/formats/imu/imu_text.h"

#include <cstdio>
#include <string>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/parse_error.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {

namespace {

// Parses text as lines separated by '\n' (k separators: k + 1 lines, the last possibly empty)
// into values; line_number counts lines across calls.
void ParseLines(std::string_view text, const std::string& name, std::size_t& line_number,
                std::vector<double>& values) {
  std::size_t pos = 0;
  for (bool more = true; more;) {
    const std::size_t end = text.find('\n', pos);
    more = end != std::string_view::npos;
    const std::size_t stop = more ? end : text.size();
    std::string_view line = text.substr(pos, stop - pos);
    pos = stop + 1;
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // BOM
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    line = Trim(line);
    if (line.empty() || line.front() == '#') continue;
    double value = 0.0;
    if (!ParseDouble(line, value)) {
      const std::string shown(line.substr(0, 40));
      throw ParseError(name, line_number,
                       "expected one finite number per line, got \"" + shown + "\"");
    }
    values.push_back(value);
  }
}

}  // namespace

std::vector<double> ParseRateText(std::string_view text, const std::string& name) {
  std::vector<double> values;
  values.reserve(text.size() / 8);
  std::size_t line_number = 0;
  ParseLines(text, name, line_number, values);
  return values;
}

std::vector<double> ReadRateText(const std::filesystem::path& path,
                                 const std::function<void(double)>& progress) {
  // Streams the file in 1 MiB chunks (a 10⁷-line file is ~160 MB; only the values are kept).
  std::ifstream in = OpenForReading(path);
  const std::string name = path.string();
  std::vector<double> values;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  // ~16 bytes a line for "%.9e\n"-style text; one spare slot for the in-place phase.
  if (!ec) values.reserve(static_cast<std::size_t>(size / 16) + 2);
  constexpr std::size_t kChunk = 1 << 20;
  std::string buffer;
  std::size_t line_number = 0;
  std::vector<char> chunk(kChunk);
  while (in.read(chunk.data(), static_cast<std::streamsize>(kChunk)) || in.gcount() > 0) {
    buffer.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    const std::size_t last_newline = buffer.rfind('\n');
    if (last_newline == std::string::npos) {  // a very long line: keep reading, up to a limit
      if (buffer.size() > LineReader::kMaxLineBytes) {
        throw ParseError(name, line_number + 1,
                         "line longer than 1 MiB: not a text file of one number per line");
      }
      continue;
    }
    ParseLines(std::string_view(buffer).substr(0, last_newline), name, line_number, values);
    buffer.erase(0, last_newline + 1);
    if (progress && !ec && size > 0) {
      progress(
          static_cast<double>(in.tellg() < 0 ? size : static_cast<std::uintmax_t>(in.tellg())) /
          static_cast<double>(size));
    }
  }
  if (!buffer.empty()) ParseLines(buffer, name, line_number, values);
  return values;
}

}  // namespace apmap::formats
