// Opening the files of this layer, the one way in and the one way out (docs/formats.md, "Input
// and output safety").
//
// Reading: OpenForReading names the file in every error ("path: cannot open: No such file") and
// refuses, before a parser sees a byte, what no text reader here can read: a directory, a file
// with no line end in its first MiB (/dev/zero, a binary file), a NUL byte in the first MiB
// (binary, or UTF-16 text) and CR-only (old Mac) line endings. An input that cannot seek (a pipe,
// `<(cat file)`, /dev/stdin, a character device) is read once, into memory, the first time it
// is opened; later opens of the same path in this process replay those bytes, so that code that
// sniffs a format and then reads the file gets the same bytes twice.
//
// Writing: WriteFileAtomically is the only way this layer writes a file. The bytes go to a
// temporary file in the target's folder, are flushed to the disk (fsync) and only then renamed
// over the target, so a failed or interrupted run leaves the old output as it was and never a
// half-written one.
//
// Inputs and outputs: CheckNoOutputIsAnInput compares paths by file identity (device and inode),
// so that a command can refuse, before it writes anything, to overwrite one of its inputs.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace apmap::formats {

// The first kSniffBytes of every input must hold a line end ('\n') unless the input is shorter.
// 1 MiB: ~10× the longest line of any supported format (an MS ILC WiFi scan of ~300 APs).
inline constexpr std::size_t kSniffBytes = std::size_t{1} << 20;

// Opens path for binary reading; throws ParseError(path, line, ...) when it cannot or when the
// first kSniffBytes are not text (see above; line is where the problem is, 0 for the whole
// file). A non-seekable input is spooled into memory (it costs its size in RAM).
std::ifstream OpenForReading(const std::filesystem::path& path);

// Writes path through write(out): into a temporary file next to path (".<name>.tmp-XXXXXX"),
// fsync'd, then renamed over path. If write throws or any write, flush or sync fails, the
// temporary file is removed, path is left untouched and the error propagates (a failed write
// is a std::runtime_error naming path). The new file gets the permissions of the file it
// replaces, or 0666 & ~umask. A symlink is followed (its target is replaced); a target that is
// not a regular file (/dev/null, /dev/stdout, a pipe) is written in place, as it cannot be
// renamed over. path's folder must exist.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write);

// An error message if an output is the same file as an input ("OUT is the input IN: refusing
// to overwrite it"), nullopt otherwise. Identity is the file's device and inode
// (std::filesystem::equivalent), so "./m.csv" and "m.csv", hard links and symlinks all match;
// outputs that do not exist yet and empty paths (an option not given) are fine. Inputs that are
// folders match an output that is that folder.
std::optional<std::string> CheckNoOutputIsAnInput(
    const std::vector<std::filesystem::path>& inputs,
    const std::vector<std::filesystem::path>& outputs);

}  // namespace apmap::formats
