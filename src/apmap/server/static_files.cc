#include "apmap/server/static_files.h"

#include <httplib.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace apmap::server {
namespace {

namespace fs = std::filesystem;

// By extension, lower case; what the page, Leaflet and floor images use.
constexpr std::pair<const char*, const char*> kContentTypes[] = {
    {".html", "text/html; charset=utf-8"},
    {".js", "text/javascript; charset=utf-8"},
    {".css", "text/css; charset=utf-8"},
    {".json", "application/json"},
    {".map", "application/json"},
    {".png", "image/png"},
    {".jpg", "image/jpeg"},
    {".jpeg", "image/jpeg"},
    {".gif", "image/gif"},
    {".webp", "image/webp"},
    {".svg", "image/svg+xml"},
    {".ico", "image/x-icon"},
    {".txt", "text/plain; charset=utf-8"},
};

// Segments that name a plain file or folder: no traversal, no hidden files, nothing a
// platform could read as a separator or terminator.
bool SafeSegment(const std::string& s) {
  if (s.empty() || s.front() == '.' || s.size() > 255) return false;
  return std::none_of(s.begin(), s.end(), [](char c) {
    return c == '\\' || c == '\0' || static_cast<unsigned char>(c) < 0x20;
  });
}

std::string ETag(const struct stat& st) {
  std::ostringstream out;
  out << '"' << std::hex << static_cast<unsigned long long>(st.st_size) << '-'
      << static_cast<long long>(st.st_mtim.tv_sec) << '-' << st.st_mtim.tv_nsec << '"';
  return out.str();
}

void NotFound(httplib::Response& res, const std::string& what) {
  res.status = 404;
  res.set_content("not found: " + what + "\n", "text/plain; charset=utf-8");
}

// Serves root/relative with its type, ETag and cache policy.
void ServeFile(const httplib::Request& req, httplib::Response& res, const std::string& root,
               const std::string& relative, const std::string& cache_control,
               std::uint64_t max_file_bytes) {
  const std::optional<std::string> path = ResolveUnder(root, relative);
  struct stat st {};
  if (!path || ::stat(path->c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<std::uint64_t>(st.st_size) > max_file_bytes) {
    return NotFound(res, req.path);
  }
  const std::string etag = ETag(st);
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", cache_control);
  res.set_header("X-Content-Type-Options", "nosniff");
  const std::string type = ContentTypeFor(*path);
  if (type.rfind("text/html", 0) == 0) {
    // The page talks only to its own origin; Leaflet sets inline styles (positions, sizes).
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' data: blob:; style-src 'self' "
                   "'unsafe-inline'; connect-src 'self'; frame-ancestors 'none'");
    res.set_header("Referrer-Policy", "no-referrer");
  }
  if (req.get_header_value("If-None-Match") == etag) {
    res.status = 304;
    return;
  }
  std::ifstream in(*path, std::ios::binary);
  std::string body(static_cast<std::size_t>(st.st_size), '\0');
  in.read(body.data(), static_cast<std::streamsize>(body.size()));
  if (!in || in.gcount() != static_cast<std::streamsize>(body.size())) {
    return NotFound(res, req.path);  // shrank or vanished since stat: as if missing
  }
  res.status = 200;
  res.set_header("Content-Type", type);
  res.body = std::move(body);
}

}  // namespace

std::string DefaultWebRoot() {
  // An installed apmap (bin/apmap) finds its page in ../share/apmap/map; a build tree uses the
  // source tree's web/map (APMAP_WEB_ROOT at configure time).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / APMAP_INSTALL_WEB_ROOT_REL;
    if (fs::is_regular_file(installed / "index.html", ec)) return installed.string();
  }
  return APMAP_DEFAULT_WEB_ROOT;
}
std::string DefaultLeafletDir() { return APMAP_DEFAULT_LEAFLET_DIR; }

std::optional<std::string> ResolveUnder(const std::string& root, const std::string& relative) {
  if (root.empty() || relative.empty()) return std::nullopt;
  fs::path joined;
  std::size_t start = 0;
  while (start <= relative.size()) {
    const std::size_t slash = std::min(relative.find('/', start), relative.size());
    const std::string segment = relative.substr(start, slash - start);
    if (!SafeSegment(segment)) return std::nullopt;
    joined /= segment;
    start = slash + 1;
  }
  std::error_code ec;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path real = fs::canonical(real_root / joined, ec);  // resolves every symlink
  if (ec || !fs::is_regular_file(real, ec)) return std::nullopt;
  // Inside the root: the root's components are a prefix of the file's.
  const auto [r, f] = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
  if (r != real_root.end() || f == real.end()) return std::nullopt;
  return real.string();
}

std::string ContentTypeFor(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& [e, type] : kContentTypes) {
    if (ext == e) return type;
  }
  return "application/octet-stream";
}

void RegisterStaticFiles(httplib::Server& http, const StaticFilesOptions& options,
                         const RouteWrapper& wrap) {
  const StaticFilesOptions o = options;
  const std::string revalidate = "no-cache";
  const std::string packaged = "public, max-age=86400";
  const auto route = [&](const std::string& pattern, const std::string& label,
                         StaticHandler handler) {
    const StaticHandler wrapped = wrap(label, std::move(handler));
    http.Get(pattern,
             [wrapped](const httplib::Request& req, httplib::Response& res) { wrapped(req, res); });
  };
  route("/map", "GET /map/",
        [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/map/", 301); });
  route("/map/", "GET /map/", [o, revalidate](const httplib::Request& req, httplib::Response& res) {
    ServeFile(req, res, o.web_root, "index.html", revalidate, o.max_file_bytes);
  });
  route("/map/leaflet/(.+)", "GET /map/leaflet/*",
        [o, packaged](const httplib::Request& req, httplib::Response& res) {
          ServeFile(req, res, o.leaflet_dir, req.matches[1].str(), packaged, o.max_file_bytes);
        });
  route("/map/sites/(.+)", "GET /map/sites/*",
        [o, revalidate](const httplib::Request& req, httplib::Response& res) {
          ServeFile(req, res, o.floor_dir, req.matches[1].str(), revalidate, o.max_file_bytes);
        });
  route("/map/(.+)", "GET /map/*",
        [o, revalidate](const httplib::Request& req, httplib::Response& res) {
          ServeFile(req, res, o.web_root, req.matches[1].str(), revalidate, o.max_file_bytes);
        });
}

}  // namespace apmap::server
