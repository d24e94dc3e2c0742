// Line-oriented text reading shared by every parser: a line reader that knows its file name and
// line number, allocation-free field splitting, and strict number parsing (std::from_chars:
// no locale, no trailing garbage, NaN and infinity rejected unless asked for).
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/formats/parse_error.h"

namespace apmap::formats {

// Reads lines from a stream; strips a trailing '\r' and a UTF-8 byte-order mark on line 1.
class LineReader {
 public:
  LineReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

  // Next line (without its newline); false at end of input.
  bool Next(std::string_view& line);

  std::size_t line_number() const { return line_number_; }
  const std::string& name() const { return name_; }

  // Throws ParseError at the current line.
  [[noreturn]] void Fail(const std::string& reason) const;

 private:
  std::istream& in_;
  std::string name_;
  std::string buffer_;
  std::size_t line_number_ = 0;
};

// Splits line at every delim into out (cleared first). Fields view into line.
void SplitFields(std::string_view line, char delim, std::vector<std::string_view>& out);

// Removes leading and trailing spaces and tabs.
std::string_view Trim(std::string_view s);

// Strict parses; false for empty text, trailing characters, overflow, or non-finite values.
bool ParseDouble(std::string_view text, double& value);
bool ParseInt64(std::string_view text, std::int64_t& value);

// Column lookup by name for CSV files whose columns are matched by name.
class CsvHeader {
 public:
  explicit CsvHeader(const std::vector<std::string_view>& fields);
  std::optional<std::size_t> Find(std::string_view name) const;
  // Throws ParseError (at reader's line) naming the missing column.
  std::size_t Require(std::string_view name, const LineReader& reader) const;
  std::size_t size() const { return names_.size(); }

 private:
  std::vector<std::string> names_;
};

}  // namespace apmap::formats
