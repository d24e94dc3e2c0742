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

#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {

// Reads lines from a stream; strips a trailing '\r' (CRLF files) and a UTF-8 byte-order mark on
// line 1. Refuses (ParseError) a line longer than kMaxLineBytes and a first line with a CR
// inside it (CR-only line endings, which every reader here would see as one line).
class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;  // as file_io's kSniffBytes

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

// Splits one CSV line at commas, RFC 4180 quoting: a field that starts with '"' runs to the next
// lone '"', and "" inside it stands for one '"'. Unquoted fields view into line; quoted fields
// view into scratch (overwritten by the next call). Returns false for a malformed line (an
// unterminated quote, or text between a closing quote and the next comma). Quoted line breaks
// are not supported: every reader here is line based. A line without '"' takes the fast path of
// SplitFields.
bool SplitCsvFields(std::string_view line, std::vector<std::string_view>& out,
                    std::string& scratch);

// Appends field to out, quoted per RFC 4180 when it contains ',', '"' or leading/trailing
// blanks; CR and LF (which no line-based reader could read back) are written as spaces.
void AppendCsvField(std::string_view field, std::string& out);

// Removes leading and trailing spaces and tabs.
std::string_view Trim(std::string_view s);

// Strict parses; false for empty text, trailing characters, overflow, or non-finite values.
bool ParseDouble(std::string_view text, double& value);
bool ParseInt64(std::string_view text, std::int64_t& value);

// a − b of integer clock ticks (ms, ns) when it is exact as a double (|a − b| ≤ 2^53) and does
// not overflow; false otherwise. Readers subtract the first tick before converting to seconds.
bool ExactTickDifference(std::int64_t a, std::int64_t b, double& difference);

// text in single quotes for an error message, cut to 40 bytes ("...") and escaped
// (EscapeForMessage: a control byte shows as \xNN), so that a message stays one readable line
// whatever the input.
std::string QuoteForMessage(std::string_view text);

// Column lookup by name for CSV files whose columns are matched by name.
class CsvHeader {
 public:
  // fields: the header line's fields (trimmed here). Throws ParseError at reader's line when a
  // name appears twice (empty names, e.g. from trailing commas, are allowed to repeat).
  CsvHeader(const std::vector<std::string_view>& fields, const LineReader& reader);
  std::optional<std::size_t> Find(std::string_view name) const;
  // Throws ParseError (at reader's line) naming the missing column.
  std::size_t Require(std::string_view name, const LineReader& reader) const;
  std::size_t size() const { return names_.size(); }

 private:
  std::vector<std::string> names_;
};

}  // namespace apmap::formats
