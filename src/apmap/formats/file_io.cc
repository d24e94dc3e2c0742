#include "apmap/formats/file_io.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "apmap/formats/parse_error.h"

namespace apmap::formats {

std::ifstream OpenForReading(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ParseError(path.string(), 0, "cannot open: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path.string(), 0, std::string("cannot open: ") + std::strerror(errno));
  return in;
}

std::ofstream OpenForWriting(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  }
  return out;
}

void FinishWriting(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace apmap::formats
