// The web pages (web/: board, room, trainee and log-in pages) served by `smart-trocar serve` as static
// files, confined to one directory: a request path is resolved only when every segment is a plain name
// (no "..", ".", empty segment, backslash or NUL, after httplib's percent-decoding, so "%2e%2e" is
// refused too) and the file it names, symlinks resolved, is a regular file inside the canonical root.
// Anything else is a 404 with no hint of why, so the server's layout cannot be probed.
// Thread-safety: StaticFiles is immutable after construction; serve() may run on many threads at once.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

// Declared, not included: httplib.h must come after Eigen in any file that has both (router.h says why).
namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace st::server::api {

// The directory of the web pages: `configured` when non-empty (must exist), else the source tree's web/
// (ST_SOURCE_DIR, a development build), else <executable>/../share/smart-trocar/web (an install).
// Nothing when no candidate exists; throws std::invalid_argument when `configured` is not a directory.
std::optional<std::filesystem::path> FindWebRoot(const std::string& configured);

// Content-Type by file extension; application/octet-stream for unknown ones.
std::string ContentTypeOf(const std::filesystem::path& file);

class StaticFiles {
 public:
  explicit StaticFiles(const std::filesystem::path& root);  // throws std::invalid_argument if not a directory

  // The file that a decoded request path ("/", "/board.html", "/js/app.js") names inside the root, or
  // nothing when it is outside, unsafe or missing. "/" and directories map to their index.html.
  std::optional<std::filesystem::path> resolve(const std::string& request_path) const;

  // Registers GET and HEAD handlers for every path not taken by the routes mounted before. /api/ paths
  // are left to the catalogue's 404.
  void mount(httplib::Server& server) const;

  const std::filesystem::path& root() const { return root_; }

 private:
  void serve(const httplib::Request& req, httplib::Response& res) const;
  std::filesystem::path root_;  // canonical
};

}  // namespace st::server::api
