// 48-bit MAC addresses (WiFi BSSIDs, BLE device addresses) in apmap's one spelling:
// six lower-case hex pairs separated by ':' ("04:40:a9:a1:6b:73"), the form MS ILC logs use.
// Readers accept ':' or '-' separators and either case (IPIN logs and Windows tools write
// upper case or hyphens) and normalise; anything else is not a MAC.
#pragma once

#include <string>
#include <string_view>

namespace apmap::formats {

// Writes the normalised form of text (surrounding blanks ignored) to out and returns true when
// text is a MAC address; returns false (out unspecified) otherwise.
bool NormalizeMac(std::string_view text, std::string& out);

}  // namespace apmap::formats
