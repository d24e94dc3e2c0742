#include "apmap/formats/text/text_fields.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

namespace apmap::formats {

bool LineReader::Next(std::string_view& line) {
  // istream::getline into a buffer that grows to kMaxLineBytes: a line end that never comes
  // (/dev/zero, a binary file) costs at most that much memory before it is refused.
  if (buffer_.size() < 256) buffer_.resize(256);
  std::size_t length = 0;
  while (true) {
    in_.getline(buffer_.data() + length, static_cast<std::streamsize>(buffer_.size() - length));
    const auto extracted = static_cast<std::size_t>(in_.gcount());
    if (in_.eof() || !in_.fail()) {
      // A whole line (the delimiter counted in gcount unless the input ended first).
      length += in_.eof() ? extracted : extracted - 1;
      if (length == 0 && in_.eof() && extracted == 0) return false;
      if (in_.fail()) in_.clear(std::ios::eofbit);  // a last line without '\n'
      break;
    }
    if (extracted == 0 && length == 0) return false;  // nothing left (failbit, no eof)
    // The buffer filled up before the line ended.
    length += extracted;
    if (length >= kMaxLineBytes) {
      ++line_number_;
      Fail("line longer than " + std::to_string(kMaxLineBytes >> 20) +
           " MiB: not a text file of this format (binary data?)");
    }
    in_.clear();
    buffer_.resize(std::min(buffer_.size() * 2, kMaxLineBytes + 1));
  }
  ++line_number_;
  std::string_view view(buffer_.data(), length);
  if (!view.empty() && view.back() == '\r') view.remove_suffix(1);
  if (line_number_ == 1) {
    if (view.substr(0, 3) == "\xEF\xBB\xBF") view.remove_prefix(3);
    // A file with CR-only (old Mac) line ends is one long first line with CRs inside.
    if (view.find('\r') != std::string_view::npos) {
      Fail(
          "CR-only (old Mac) line endings are not supported: convert them to LF first "
          "(tr '\\r' '\\n' < in > out)");
    }
  }
  line = view;
  return true;
}

void LineReader::Fail(const std::string& reason) const {
  throw ParseError(name_, line_number_, reason);
}

void SplitFields(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(delim, start);
    if (end == std::string_view::npos) {
      out.push_back(line.substr(start));
      return;
    }
    out.push_back(line.substr(start, end - start));
    start = end + 1;
  }
}

bool SplitCsvFields(std::string_view line, std::vector<std::string_view>& out,
                    std::string& scratch) {
  if (line.find('"') == std::string_view::npos) {
    SplitFields(line, ',', out);
    return true;
  }
  out.clear();
  scratch.clear();
  // Unescaped text is never longer than the line: reserving it keeps the views stable.
  scratch.reserve(line.size());
  std::size_t pos = 0;
  while (true) {
    if (pos < line.size() && line[pos] == '"') {
      const std::size_t begin = scratch.size();
      ++pos;
      while (true) {
        const std::size_t quote = line.find('"', pos);
        if (quote == std::string_view::npos) return false;  // unterminated quote
        scratch.append(line.substr(pos, quote - pos));
        pos = quote + 1;
        if (pos < line.size() && line[pos] == '"') {  // "" -> "
          scratch.push_back('"');
          ++pos;
          continue;
        }
        break;
      }
      out.emplace_back(scratch.data() + begin, scratch.size() - begin);
      if (pos == line.size()) return true;
      if (line[pos] != ',') return false;  // text after the closing quote
      ++pos;
    } else {
      const std::size_t comma = line.find(',', pos);
      const std::string_view field =
          line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
      if (field.find('"') != std::string_view::npos) return false;  // stray quote
      out.push_back(field);
      if (comma == std::string_view::npos) return true;
      pos = comma + 1;
    }
  }
}

void AppendCsvField(std::string_view field, std::string& out) {
  const bool needs_quotes = field.find_first_of(",\"\r\n") != std::string_view::npos ||
                            (!field.empty() && (field.front() == ' ' || field.front() == '\t' ||
                                                field.back() == ' ' || field.back() == '\t'));
  if (!needs_quotes) {
    out.append(field);
    return;
  }
  out.push_back('"');
  for (const char c : field) {
    if (c == '"') {
      out.append("\"\"");
    } else if (c == '\r' || c == '\n') {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  out.push_back('"');
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool ParseDouble(std::string_view text, double& value) {
  text = Trim(text);
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool ParseInt64(std::string_view text, std::int64_t& value) {
  text = Trim(text);
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

bool ExactTickDifference(std::int64_t a, std::int64_t b, double& difference) {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(a, b, &d)) return false;
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  if (d > kExact || d < -kExact) return false;
  difference = static_cast<double>(d);
  return true;
}

std::string QuoteForMessage(std::string_view text) {
  constexpr std::size_t kMaxBytes = 40;
  std::string out(1, '\'');
  out += EscapeForMessage(text.substr(0, kMaxBytes));
  if (text.size() > kMaxBytes) out += "...";
  out.push_back('\'');
  return out;
}

CsvHeader::CsvHeader(const std::vector<std::string_view>& fields, const LineReader& reader) {
  names_.reserve(fields.size());
  for (const auto field : fields) {
    const std::string_view name = Trim(field);
    if (!name.empty()) {
      if (const auto first = Find(name)) {
        reader.Fail("duplicate column " + QuoteForMessage(name) + " in header (columns " +
                    std::to_string(*first + 1) + " and " + std::to_string(names_.size() + 1) +
                    "): which one holds the data is ambiguous");
      }
    }
    names_.emplace_back(name);
  }
}

std::optional<std::size_t> CsvHeader::Find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvHeader::Require(std::string_view name, const LineReader& reader) const {
  if (auto index = Find(name)) return *index;
  reader.Fail("missing column '" + std::string(name) + "' in header");
}

}  // namespace apmap::formats
