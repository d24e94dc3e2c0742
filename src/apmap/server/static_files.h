// The web map's static files under /map/ (issue 11, docs/server.md "Web map"): the page
// (index.html, map.js, map.css from the web root), Leaflet under /map/leaflet/ (Debian's
// libjs-leaflet folder, not copied into the repository) and the optional floor images under
// /map/sites/{site}/ (floors.json and the images it names).
//
// Safety: a URL path is served only when every segment is a plain name (no "..", ".", empty
// or hidden segment, no backslash or NUL) and the file it names, with every symlink resolved
// (realpath), is a regular file inside the resolved root. Everything else is 404, so a request
// cannot tell a refused path from a missing one.
// Caching: every answer has an ETag (size and modification time); If-None-Match gives 304.
// Leaflet (a packaged, versioned library) may be cached a day; the page, its script and the
// floor images are revalidated every time (no-cache) so that an upgrade shows at once.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace apmap::server {

struct StaticFilesOptions {
  std::string web_root;     // folder with index.html; empty or absent: /map/ is 404
  std::string leaflet_dir;  // folder with leaflet.js, leaflet.css, images/; empty: none
  std::string floor_dir;    // optional: FLOOR_DIR/{site}/floors.json and its images; empty: none
  std::uint64_t max_file_bytes = 64u << 20;  // a larger file is 404 (floor images are < this)
};

// The defaults: the web root of an installed apmap (<prefix>/share/apmap/map beside
// <prefix>/bin/apmap) when it exists, else the build's APMAP_WEB_ROOT (CMake cache variable,
// default the source tree's web/map); Leaflet: APMAP_LEAFLET_DIR (default Debian's
// /usr/share/javascript/leaflet).
std::string DefaultWebRoot();
std::string DefaultLeafletDir();

// The real path of `relative` (a decoded URL path below a route prefix, '/'-separated) inside
// `root`, when it is safe (see above) and a regular file; nullopt otherwise.
std::optional<std::string> ResolveUnder(const std::string& root, const std::string& relative);

// Content-Type by file extension (lower-cased); application/octet-stream when unknown.
std::string ContentTypeFor(const std::string& path);

// Wraps a route's handler (the server's metrics label and exception guard).
using StaticHandler = std::function<void(const httplib::Request&, httplib::Response&)>;
using RouteWrapper = std::function<StaticHandler(const std::string& route, StaticHandler)>;

// Registers GET (and HEAD) /map, /map/, /map/leaflet/*, /map/sites/*, /map/* on `http`.
// Register before any broader route. Missing folders are not an error: their routes are 404.
void RegisterStaticFiles(httplib::Server& http, const StaticFilesOptions& options,
                         const RouteWrapper& wrap);

}  // namespace apmap::server
