#include "apmap/formats/parse_error.h"

#include <utility>

namespace apmap::formats {
namespace {
std::string Compose(const std::string& file, std::size_t line, const std::string& reason) {
  if (line == 0) return file + ": " + reason;
  return file + ":" + std::to_string(line) + ": " + reason;
}
}  // namespace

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
