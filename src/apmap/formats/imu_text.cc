#include "apmap/formats/imu_text.h"

#include <cstdio>
#include <string>

#include "apmap/formats/file_io.h"
#include "apmap/formats/parse_error.h"
#include "apmap/formats/text_fields.h"

namespace apmap::formats {

std::vector<double> ParseRateText(std::string_view text, const std::string& name) {
  std::vector<double> values;
  values.reserve(text.size() / 8);
  std::size_t line_number = 0;
  std::size_t pos = 0;
  if (text.starts_with("\xEF\xBB\xBF")) pos = 3;  // UTF-8 byte-order mark
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::size_t stop = end == std::string_view::npos ? text.size() : end;
    std::string_view line = text.substr(pos, stop - pos);
    pos = stop + 1;
    ++line_number;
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
  return values;
}

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  std::string content;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) content.reserve(static_cast<std::size_t>(size));
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    content.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  return content;
}

std::vector<double> ReadRateText(const std::filesystem::path& path) {
  return ParseRateText(ReadWholeFile(path), path.string());
}

}  // namespace apmap::formats
