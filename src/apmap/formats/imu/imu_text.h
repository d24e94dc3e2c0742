// The plain rate-sample text file of `apmap allan --rate HZ`: one number a line (gyroscope
// rad/s or accelerometer m/s²), uniformly sampled at a rate given separately. Blank lines and
// lines starting with '#' are skipped; leading/trailing spaces, tabs and a trailing '\r' are
// allowed. Anything else — text, two numbers on a line, NaN or infinity — is a ParseError
// "file:line: ..." (nothing is dropped silently). The whole input is scanned in one pass with
// std::from_chars (see docs/performance.md for its speed).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace apmap::formats {

// Parses text (the whole file content); name is used in messages.
std::vector<double> ParseRateText(std::string_view text, const std::string& name);

// Reads and parses path in 1 MiB chunks (ParseError at line 0 when it cannot be read).
// progress, when set, is called after each chunk with the fraction of the file read (0…1).
std::vector<double> ReadRateText(const std::filesystem::path& path,
                                 const std::function<void(double)>& progress = {});

}  // namespace apmap::formats
