#include "server/api/static_files.h"

#include <httplib.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>
#include <utility>

namespace st::server::api {

namespace fs = std::filesystem;

namespace {

// The pages' policy (DESIGN.md, "HTTP API"): nothing but this server, no inline script or style.
constexpr const char* kPagePolicy =
    "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; connect-src 'self'; "
    "frame-ancestors 'none'";

// Largest file served, bytes: the pages are a few tens of kB; anything bigger is not one of them.
constexpr std::uintmax_t kMaxFileBytes = 8u << 20;

bool IsInside(const fs::path& root, const fs::path& file) {
  auto r = root.begin(), f = file.begin();
  for (; r != root.end(); ++r, ++f)
    if (f == file.end() || *r != *f) return false;
  return f != file.end();
}

std::optional<fs::path> ExecutableDir() {
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return std::nullopt;
  return fs::path(std::string(buf.data(), static_cast<std::size_t>(n))).parent_path();
}

}  // namespace

std::optional<fs::path> FindWebRoot(const std::string& configured) {
  std::error_code ec;
  if (!configured.empty()) {
    if (!fs::is_directory(configured, ec)) throw std::invalid_argument("web_root '" + configured + "' is not a directory");
    return fs::path(configured);
  }
#ifdef ST_SOURCE_DIR
  if (const fs::path source = fs::path(ST_SOURCE_DIR) / "web"; fs::is_directory(source, ec)) return source;
#endif
  if (const auto exe = ExecutableDir()) {
    const fs::path installed = *exe / ".." / "share" / "smart-trocar" / "web";
    if (fs::is_directory(installed, ec)) return installed;
  }
  return std::nullopt;
}

std::string ContentTypeOf(const fs::path& file) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {".html", "text/html; charset=utf-8"},  {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"}, {".mjs", "text/javascript; charset=utf-8"},
      {".json", "application/json"},            {".svg", "image/svg+xml"},
      {".png", "image/png"},                    {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},    {".woff2", "font/woff2"}};
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& [e, type] : kTypes)
    if (ext == e) return type;
  return "application/octet-stream";
}

StaticFiles::StaticFiles(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw std::invalid_argument("web root '" + root.string() + "' is not a directory");
  root_ = fs::canonical(root);
}

std::optional<fs::path> StaticFiles::resolve(const std::string& request_path) const {
  if (request_path.empty() || request_path.front() != '/') return std::nullopt;
  if (request_path.find('\0') != std::string::npos || request_path.find('\\') != std::string::npos) return std::nullopt;
  fs::path relative;
  std::size_t start = 1;
  while (start <= request_path.size()) {
    const std::size_t slash = std::min(request_path.find('/', start), request_path.size());
    const std::string segment = request_path.substr(start, slash - start);
    start = slash + 1;
    if (segment.empty()) {
      if (slash == request_path.size()) break;  // a trailing slash: the directory's index
      return std::nullopt;                      // "//": not a path any page links to
    }
    if (segment == "." || segment == ".." || segment.front() == '.') return std::nullopt;  // dotfiles included
    relative /= segment;
  }
  std::error_code ec;
  fs::path candidate = root_ / relative;
  if (fs::is_directory(candidate, ec)) candidate /= "index.html";
  // canonical() resolves every symlink: a link that leads out of the root fails the prefix test below.
  const fs::path real = fs::canonical(candidate, ec);
  if (ec || !IsInside(root_, real) || !fs::is_regular_file(real, ec)) return std::nullopt;
  return real;
}

void StaticFiles::serve(const httplib::Request& req, httplib::Response& res) const {
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("X-Frame-Options", "DENY");
  if (req.path.rfind("/api/", 0) == 0) {
    res.status = 404;  // the router's error handler writes the catalogue's body
    return;
  }
  res.set_header("Content-Security-Policy", kPagePolicy);
  const auto file = resolve(req.path);
  std::error_code ec;
  if (!file || fs::file_size(*file, ec) > kMaxFileBytes || ec) {
    res.status = 404;
    res.set_content("not found\n", "text/plain; charset=utf-8");
    return;
  }
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream body;
  if (in.is_open()) body << in.rdbuf();
  if (!in.is_open() || in.bad()) {
    res.status = 404;
    res.set_content("not found\n", "text/plain; charset=utf-8");
    return;
  }
  // Pages change with the server; revalidating costs little on a LAN and never shows a stale board.
  res.set_header("Cache-Control", "no-cache");
  res.status = 200;
  res.set_content(body.str(), ContentTypeOf(*file));
}

void StaticFiles::mount(httplib::Server& server) const {
  server.Get(R"(/.*)", [this](const httplib::Request& req, httplib::Response& res) { serve(req, res); });
}

}  // namespace st::server::api
