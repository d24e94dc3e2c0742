// Opening files for the readers and writers of this layer, with errors that name the file:
// a file that cannot be read is a ParseError at line 0 ("path: cannot open: No such file"),
// a file that cannot be written a std::runtime_error naming the path.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace apmap::formats {

// Opens path for binary reading; throws ParseError(path, 0, ...) when it cannot.
std::ifstream OpenForReading(const std::filesystem::path& path);

// Opens (truncates) path for binary writing; throws std::runtime_error when it cannot.
std::ofstream OpenForWriting(const std::filesystem::path& path);

// Flushes out and throws std::runtime_error naming path if any write failed.
void FinishWriting(std::ofstream& out, const std::filesystem::path& path);

}  // namespace apmap::formats
