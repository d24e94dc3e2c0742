#include "apmap/formats/text/mac_address.h"

#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {
int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool NormalizeMac(std::string_view text, std::string& out) {
  text = Trim(text);
  constexpr std::size_t kLength = 17;  // "xx:xx:xx:xx:xx:xx"
  if (text.size() != kLength) return false;
  const char separator = text[2];
  if (separator != ':' && separator != '-') return false;
  out.resize(kLength);
  constexpr char kDigits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < kLength; ++i) {
    if (i % 3 == 2) {
      if (text[i] != separator) return false;
      out[i] = ':';
      continue;
    }
    const int value = HexValue(text[i]);
    if (value < 0) return false;
    out[i] = kDigits[value];
  }
  return true;
}

}  // namespace apmap::formats
