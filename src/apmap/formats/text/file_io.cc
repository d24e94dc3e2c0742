#include "apmap/formats/text/file_io.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {
namespace {

namespace fs = std::filesystem;

std::string ErrnoText() { return std::strerror(errno); }

// 1-based line of byte offset pos.
std::size_t LineOf(std::string_view text, std::size_t pos) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

// Refuses a head (the first bytes of an input) that no line reader could read; more = the input
// goes on after head.
void CheckTextHead(std::string_view head, bool more, const std::string& name) {
  if (head.find('\n') == std::string_view::npos) {
    const std::size_t cr = head.find('\r');
    if (cr != std::string_view::npos && (cr + 1 < head.size() || more)) {
      throw ParseError(name, 1,
                       "CR-only (old Mac) line endings are not supported: convert them to LF "
                       "first (tr '\\r' '\\n' < in > out)");
    }
    if (more) {
      throw ParseError(name, 1,
                       "no line end in the first 1 MiB: not a text file (binary data, or a "
                       "device such as /dev/zero?)");
    }
  }
  const std::size_t nul = head.find('\0');
  if (nul != std::string_view::npos) {
    throw ParseError(name, LineOf(head, nul),
                     "NUL byte: not a text file (binary data, or UTF-16 text: save it as UTF-8)");
  }
}

// Inputs that cannot seek, read once and kept in memory files (memfd) by device and inode, so
// that a second open replays them.
struct SpoolCache {
  std::mutex mutex;
  std::map<std::pair<dev_t, ino_t>, int> descriptors;
};

SpoolCache& Spools() {
  static SpoolCache cache;
  return cache;
}

std::ifstream OpenDescriptor(int fd, const std::string& name) {
  std::ifstream in("/proc/self/fd/" + std::to_string(fd), std::ios::binary);
  if (!in) throw ParseError(name, 0, "cannot reopen the copy of this stream: " + ErrnoText());
  return in;
}

void WriteAll(int fd, const char* data, std::size_t size, const std::string& name) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ParseError(name, 0, "cannot keep a copy of this stream in memory: " + ErrnoText());
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

std::ifstream OpenSpooled(const fs::path& path, const struct stat& st) {
  const std::string name = path.string();
  SpoolCache& cache = Spools();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  const auto key = std::make_pair(st.st_dev, st.st_ino);
  if (const auto it = cache.descriptors.find(key); it != cache.descriptors.end()) {
    return OpenDescriptor(it->second, name);
  }
  std::ifstream raw(path, std::ios::binary);
  if (!raw) throw ParseError(name, 0, "cannot open: " + ErrnoText());
  const int fd = ::memfd_create("apmap-input", MFD_CLOEXEC);
  if (fd < 0) throw ParseError(name, 0, "cannot keep a copy of this stream: " + ErrnoText());
  try {
    std::string head;
    std::vector<char> chunk(std::size_t{1} << 16);
    bool checked = false;
    while (raw.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || raw.gcount() > 0) {
      const auto n = static_cast<std::size_t>(raw.gcount());
      if (!checked) {
        const std::size_t taken = std::min(n, kSniffBytes - head.size());
        head.append(chunk.data(), taken);
        if (head.size() == kSniffBytes) {
          CheckTextHead(head, taken < n || raw.peek() != std::char_traits<char>::eof(), name);
          checked = true;
          head.clear();
          head.shrink_to_fit();
        }
      }
      WriteAll(fd, chunk.data(), n, name);
    }
    if (raw.bad()) throw ParseError(name, 0, "read failed");
    if (!checked) CheckTextHead(head, false, name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  cache.descriptors.emplace(key, fd);
  return OpenDescriptor(fd, name);
}

mode_t DefaultFileMode() {
  // umask can only be read by setting it; outputs are written by one thread at a time.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

// Removes the temporary file unless the rename happened.
class TemporaryFile {
 public:
  TemporaryFile(fs::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const fs::path& path() const { return path_; }
  int fd() const { return fd_; }
  int Close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result;
  }
  void MarkRenamed() { renamed_ = true; }

 private:
  fs::path path_;
  int fd_;
  bool renamed_ = false;
};

[[noreturn]] void WriteFailed(const fs::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": cannot write: " + what);
}

void WriteInPlace(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) WriteFailed(path, ErrnoText());
  write(out);
  out.flush();
  if (!out) WriteFailed(path, "write failed");
}

}  // namespace

std::ifstream OpenForReading(const fs::path& path) {
  const std::string name = path.string();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ParseError(name, 0, "cannot open: " + ErrnoText());
  if (S_ISDIR(st.st_mode)) throw ParseError(name, 0, "cannot open: is a directory");
  if (!S_ISREG(st.st_mode)) return OpenSpooled(path, st);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(name, 0, "cannot open: " + ErrnoText());
  const auto file_size = static_cast<std::uintmax_t>(st.st_size);
  std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(file_size, kSniffBytes)),
                   '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  CheckTextHead(head, file_size > head.size(), name);
  in.clear();
  in.seekg(0);
  return in;
}

void WriteFileAtomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  fs::path target = path;
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path resolved = fs::canonical(path, ec);
    if (!ec) target = resolved;  // a dangling link is replaced by the file
  }
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) WriteFailed(path, "is a directory");
  if (exists && !S_ISREG(st.st_mode)) {
    WriteInPlace(target, write);
    return;
  }
  const mode_t mode = exists ? static_cast<mode_t>(st.st_mode & 07777) : DefaultFileMode();

  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string temp_name(1, '.');
  temp_name += target.filename().string();
  temp_name += ".tmp-XXXXXX";
  std::string pattern = (folder / temp_name).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    WriteFailed(path, "cannot create a temporary file in " + folder.string() + ": " + ErrnoText());
  TemporaryFile temp(pattern, fd);
  {
    std::ofstream out(temp.path(), std::ios::binary | std::ios::trunc);
    if (!out) WriteFailed(path, ErrnoText());
    write(out);
    out.flush();
    if (!out) WriteFailed(path, "write failed");
    out.close();
    if (out.fail()) WriteFailed(path, "write failed");
  }
  if (::fchmod(temp.fd(), mode) != 0) WriteFailed(path, ErrnoText());
  if (::fsync(temp.fd()) != 0) WriteFailed(path, "cannot sync to disk: " + ErrnoText());
  if (temp.Close() != 0) WriteFailed(path, ErrnoText());
  if (::rename(temp.path().c_str(), target.c_str()) != 0) {
    WriteFailed(path, "cannot rename " + temp.path().string() + ": " + ErrnoText());
  }
  temp.MarkRenamed();
  // The rename is durable once the folder is synced; a failure here loses nothing already
  // written, so it is not an error.
  const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd >= 0) {
    ::fsync(folder_fd);
    ::close(folder_fd);
  }
}

std::optional<std::string> CheckNoOutputIsAnInput(const std::vector<fs::path>& inputs,
                                                  const std::vector<fs::path>& outputs) {
  for (const fs::path& output : outputs) {
    std::error_code ec;
    if (output.empty() || !fs::exists(output, ec)) continue;
    for (const fs::path& input : inputs) {
      if (input.empty()) continue;
      if (fs::equivalent(input, output, ec) && !ec) {
        return output.string() + " is the input " + input.string() +
               ": refusing to overwrite an input (choose another output path)";
      }
    }
  }
  return std::nullopt;
}

}  // namespace apmap::formats
