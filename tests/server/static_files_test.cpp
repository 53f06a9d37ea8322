// The web pages are served from one directory and nothing outside it: dot segments, percent-encoded
// traversal, absolute and backslash paths and symlinks leading out are all 404, over a raw socket as an
// attacker would send them (no client-side normalisation); files inside come with the right types.
#include "tests/server/service_fixture.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <fstream>

#include "server/api/static_files.h"
#include "tests/support.h"

namespace fs = std::filesystem;
using st::server::api::StaticFiles;

namespace {

struct WebTree {
  WebTree() {
    std::random_device rd;
    base = fs::temp_directory_path() / ("st-static-test-" + std::to_string(rd()) + std::to_string(rd()));
    root = base / "web";
    fs::create_directories(root / "js");
    fs::create_directories(root / "css");
    Write(root / "index.html", "<!doctype html><title>board</title>");
    Write(root / "js" / "app.js", "export const x = 1;");
    Write(root / "css" / "board.css", "body{}");
    Write(root / ".hidden", "dotfile");
    Write(base / "secret.txt", "SECRET-OUTSIDE");
    fs::create_symlink(base / "secret.txt", root / "leak.txt");
    fs::create_directory_symlink(base, root / "up");
    fs::create_symlink(root / "js" / "app.js", root / "alias.js");  // stays inside: allowed
  }
  ~WebTree() {
    std::error_code ec;
    fs::remove_all(base, ec);
  }
  static void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
  fs::path base, root;
};

// Sends one request line exactly as given and returns the raw response.
std::string RawGet(int port, const std::string& target) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  const std::string request = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  REQUIRE(::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size()));
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return out;
}

int StatusOf(const std::string& response) {
  return response.size() > 12 ? std::atoi(response.substr(9, 3).c_str()) : 0;
}

}  // namespace

TEST_CASE("static files resolve only to regular files inside the web root", "[server][static]") {
  WebTree tree;
  const StaticFiles files(tree.root);
  const fs::path root = fs::canonical(tree.root);
  CHECK(files.resolve("/") == root / "index.html");
  CHECK(files.resolve("/js/app.js") == root / "js" / "app.js");
  CHECK(files.resolve("/js/") == std::nullopt);  // a directory without index.html
  CHECK(files.resolve("/alias.js") == root / "js" / "app.js");
  for (const char* bad : {"/../secret.txt", "/js/../../secret.txt", "/./index.html", "/js/..", "..", "",
                          "secret.txt", "//etc/passwd", "/leak.txt", "/up/secret.txt", "/.hidden",
                          "/js\\..\\..\\secret.txt", "/missing.html"})
    CHECK_FALSE(files.resolve(bad).has_value());
  CHECK_FALSE(files.resolve(std::string("/index.html\0.png", 16)).has_value());
}

TEST_CASE("content types follow the extension", "[server][static]") {
  using st::server::api::ContentTypeOf;
  CHECK(ContentTypeOf("a/board.html") == "text/html; charset=utf-8");
  CHECK(ContentTypeOf("x.JS") == "text/javascript; charset=utf-8");
  CHECK(ContentTypeOf("x.css") == "text/css; charset=utf-8");
  CHECK(ContentTypeOf("x.svg") == "image/svg+xml");
  CHECK(ContentTypeOf("x.bin") == "application/octet-stream");
}

TEST_CASE("the service serves the web root and refuses traversal sent over the wire", "[server][static]") {
  WebTree tree;
  st::server::config::ServiceConfig config;
  config.web_root = tree.root.string();
  st::testing::TestService t(config);

  const std::string index = RawGet(t.port(), "/");
  CHECK(StatusOf(index) == 200);
  CHECK(index.find("Content-Type: text/html") != std::string::npos);
  CHECK(index.find("Content-Security-Policy: default-src 'self'") != std::string::npos);
  const std::string js = RawGet(t.port(), "/js/app.js");
  CHECK(StatusOf(js) == 200);
  CHECK(js.find("Content-Type: text/javascript") != std::string::npos);

  for (const char* attack :
       {"/../secret.txt", "/js/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2Fsecret.txt", "/js/%2e%2e/%2e%2e/secret.txt",
        "/..%2fsecret.txt", "/%252e%252e/secret.txt", "/leak.txt", "/up/secret.txt", "/up/web/../secret.txt",
        "//tmp/secret.txt", "/..\\secret.txt", "/%5c..%5csecret.txt", "/index.html%00.png", "/.hidden"}) {
    INFO(attack);
    const std::string reply = RawGet(t.port(), attack);
    CHECK(reply.find("SECRET-OUTSIDE") == std::string::npos);
    CHECK(reply.find("dotfile") == std::string::npos);
    CHECK(StatusOf(reply) >= 400);
  }
  // An absolute path in the request target (not origin-form) must not reach the file system either.
  CHECK(RawGet(t.port(), (tree.base / "secret.txt").string()).find("SECRET-OUTSIDE") == std::string::npos);

  // API paths never fall through to files: an unknown one is the catalogue's JSON 404.
  const auto api = t.get("/api/v1/no-such-thing");
  CHECK(api.status == 404);
  CHECK(api.body["error"]["code"] == "not_found");
}

TEST_CASE("the repository's web pages are found and served with their types", "[server][static]") {
  const auto root = st::server::api::FindWebRoot("");
  REQUIRE(root.has_value());
  CHECK(fs::equivalent(*root, st::testing::source_dir() / "web"));
  const StaticFiles files(*root);
  for (const char* page : {"/", "/board.html", "/room.html", "/trainee.html", "/login.html"}) {
    INFO(page);
    CHECK(files.resolve(page).has_value());
  }
  CHECK_THROWS_AS(st::server::api::FindWebRoot((st::testing::source_dir() / "no-such-dir").string()), std::invalid_argument);
}
