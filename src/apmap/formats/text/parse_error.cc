#include "apmap/formats/text/parse_error.h"

#include <utility>

namespace apmap::formats {
namespace {

// Length of the valid UTF-8 sequence at text[i] (2..4), or 0 if there is none there. Overlong
// forms, surrogates and code points above U+10FFFF are invalid (RFC 3629).
std::size_t Utf8SequenceLength(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) lo = 0xA0;  // overlong
    if (lead == 0xED) hi = 0x9F;  // surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) lo = 0x90;  // overlong
    if (lead == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

void AppendEscaped(std::string& out, unsigned char c) {
  constexpr char kHex[] = "0123456789abcdef";
  out += "\\x";
  out.push_back(kHex[c >> 4]);
  out.push_back(kHex[c & 0xF]);
}

std::string Compose(const std::string& file, std::size_t line, const std::string& reason) {
  if (line == 0) return EscapeForMessage(file) + ": " + EscapeForMessage(reason);
  return EscapeForMessage(file) + ":" + std::to_string(line) + ": " + EscapeForMessage(reason);
}

}  // namespace

std::string EscapeForMessage(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7F) {
        AppendEscaped(out, c);
      } else {
        out.push_back(text[i]);
      }
      ++i;
      continue;
    }
    const std::size_t length = Utf8SequenceLength(text, i);
    // U+0080..U+009F (C1 controls, e.g. U+009B CSI) are encoded C2 80..C2 9F.
    const bool c1 = length == 2 && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0;
    if (length == 0 || c1) {
      for (std::size_t k = 0; k < (c1 ? 2 : 1); ++k) {
        AppendEscaped(out, static_cast<unsigned char>(text[i + k]));
      }
      i += c1 ? 2 : 1;
      continue;
    }
    out.append(text.substr(i, length));
    i += length;
  }
  return out;
}

ParseError::ParseError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(Compose(file, line, reason)),
      file_(std::move(file)),
      line_(line),
      reason_(reason) {}

void ParseReport::Warn(const std::string& file, std::size_t line, const std::string& what) {
  if (warnings.size() < kMaxWarnings) warnings.push_back(Compose(file, line, what));
}

void ParseReport::Skip(std::string_view what, std::size_t count) {
  const auto it = skipped.find(what);
  if (it != skipped.end()) {
    it->second += count;
  } else {
    skipped.emplace(std::string(what), count);
  }
}

std::size_t ParseReport::SkippedTotal() const {
  std::size_t total = 0;
  for (const auto& [what, count] : skipped) total += count;
  return total;
}

}  // namespace apmap::formats
