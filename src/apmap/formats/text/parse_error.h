// The one error type of every apmap parser: "file:line: what is wrong".
//
// Parsers throw ParseError for input they cannot accept (the CLI catches it in main and exits
// non-zero); records they can skip are counted in a ParseReport instead, so that nothing is
// dropped silently.
//
// Messages quote the input, and the input may hold any bytes: every message composed here (the
// file name, the reason, the warnings) goes through EscapeForMessage, so that a control byte of
// the input never reaches a terminal raw.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace apmap::formats {

// text with every byte that a terminal could act on written as \xNN: C0 controls (including
// tab, CR and LF), DEL, the C1 controls U+0080..U+009F and bytes that are not valid UTF-8.
// Valid UTF-8 text (ö, µ, –) and backslashes are kept as they are.
std::string EscapeForMessage(std::string_view text);

class ParseError : public std::runtime_error {
 public:
  // line = 0 means the error concerns the whole file (e.g. empty or unknown format). what() is
  // "file:line: reason" with file and reason escaped (EscapeForMessage); file() and reason()
  // return them as given.
  ParseError(std::string file, std::size_t line, const std::string& reason);

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

// What a reader saw and what it skipped (documented per format).
struct ParseReport {
  std::size_t lines = 0;    // physical lines read
  std::size_t records = 0;  // records accepted
  // reason or record type -> count; std::less<> so that Skip() looks up without allocating.
  std::map<std::string, std::size_t, std::less<>> skipped;
  std::vector<std::string> warnings;  // first kMaxWarnings "file:line: ..." texts

  static constexpr std::size_t kMaxWarnings = 20;
  void Skip(std::string_view what, std::size_t count = 1);
  void Warn(const std::string& file, std::size_t line, const std::string& what);
  std::size_t SkippedTotal() const;
};

}  // namespace apmap::formats
