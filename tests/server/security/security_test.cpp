// Security requirements of issue 12: security headers on every response, rate-limited authentication
// failures, no token in logs, audit or database, owner-only files, injection-proof string routes, TLS.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "server/auth/rate_limiter.h"
#include "tests/server/security/tls_cert.h"
#include "tests/server/service_fixture.h"

using st::testing::TestService;

namespace {

const char* kCsp =
    "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; connect-src 'self'; "
    "frame-ancestors 'none'";

void CheckSecurityHeaders(const httplib::Response& r, bool api) {
  CHECK(r.get_header_value("Content-Security-Policy") == kCsp);
  CHECK(r.get_header_value_count("Content-Security-Policy") == 1);
  CHECK(r.get_header_value("X-Content-Type-Options") == "nosniff");
  CHECK(r.get_header_value("X-Frame-Options") == "DENY");
  CHECK(r.get_header_value("Referrer-Policy") == "no-referrer");
  if (api) CHECK(r.get_header_value("Cache-Control") == "no-store");
}

std::string FileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Captures std::cerr and std::clog for the scope's life.
struct CaptureStderr {
  std::stringstream text;
  std::streambuf* old_err = std::cerr.rdbuf(text.rdbuf());
  std::streambuf* old_log = std::clog.rdbuf(text.rdbuf());
  ~CaptureStderr() {
    std::cerr.rdbuf(old_err);
    std::clog.rdbuf(old_log);
  }
};

}  // namespace

TEST_CASE("every response carries the security headers: API, errors, unknown routes, static files", "[server][security]") {
  TestService t;
  auto c = t.client();
  const httplib::Headers admin = {{"Authorization", "Bearer " + t.admin_token}};
  {
    auto r = c.Get("/api/v1/board", admin);
    REQUIRE(r);
    CHECK(r->status == 200);
    CheckSecurityHeaders(*r, true);
  }
  {
    auto r = c.Get("/api/v1/board");  // 401
    REQUIRE(r);
    CHECK(r->status == 401);
    CheckSecurityHeaders(*r, true);
  }
  {
    auto r = c.Get("/api/v1/no-such-route");  // httplib's own 404 through the error handler
    REQUIRE(r);
    CHECK(r->status == 404);
    CheckSecurityHeaders(*r, true);
  }
  {
    auto r = c.Post("/api/v1/rooms", admin, "{not json", "application/json");
    REQUIRE(r);
    CHECK(r->status == 400);
    CheckSecurityHeaders(*r, true);
  }
  {
    auto r = c.Get("/healthz");
    REQUIRE(r);
    CHECK(r->status == 200);
    CheckSecurityHeaders(*r, true);
  }
}

TEST_CASE("static files get the security headers and stay confined to their folder", "[server][security]") {
  // The router's post-routing handler covers whatever answered: here httplib's own file server.
  const auto dir = std::filesystem::temp_directory_path() / ("st-static-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "index.html") << "<!doctype html><title>x</title>";
  TestService t;
  httplib::Server server;
  st::server::auth::TokenAuthenticator auth(t.store());
  st::server::api::Metrics metrics;
  st::server::api::Router router({}, auth, t.store(), metrics, {});
  router.mount(server);
  REQUIRE(server.set_mount_point("/", dir.string()));
  const int port = server.bind_to_any_port("127.0.0.1");
  std::thread thread([&] { server.listen_after_bind(); });
  httplib::Client c("127.0.0.1", port);
  auto r = c.Get("/index.html");
  REQUIRE(r);
  CHECK(r->status == 200);
  CheckSecurityHeaders(*r, false);
  auto missing = c.Get("/nothing.html");
  REQUIRE(missing);
  CHECK(missing->status == 404);
  CheckSecurityHeaders(*missing, false);
  // Confined to the folder: a secret beside it is never served, however the path is spelt.
  std::ofstream(dir.parent_path() / ("st-static-secret-" + std::to_string(::getpid()))) << "secret";
  const std::string secret = "st-static-secret-" + std::to_string(::getpid());
  for (const std::string& attack : std::vector<std::string>{"/../" + secret, "/%2e%2e/" + secret, "/..%2f" + secret, "/%2e%2e%2f" + secret,
                                   "/./../" + secret, "/index.html/../../" + secret, "//..//" + secret}) {
    auto r = c.Get(attack.c_str());
    INFO(attack);
    CHECK((!r || r->status >= 400));
    if (r) CHECK(r->body.find("secret") == std::string::npos);
  }
  std::filesystem::remove(dir.parent_path() / secret);
  server.stop();
  thread.join();
  std::filesystem::remove_all(dir);
}

TEST_CASE("failed authentications are rate-limited per address with 429 and Retry-After", "[server][security]") {
  st::server::config::ServiceConfig config;
  config.auth_max_failures = 5;
  config.auth_lockout_s = 30;
  TestService t(config);
  auto c = t.client();
  // Missing tokens are not guesses: a page without its token does not lock its address out.
  for (int i = 0; i < 20; ++i) REQUIRE(c.Get("/api/v1/board")->status == 401);
  CHECK(c.Get("/api/v1/board", {{"Authorization", "Bearer " + t.admin_token}})->status == 200);
  const httplib::Headers wrong = {{"Authorization", "Bearer st_guess"}};
  for (int i = 0; i < 4; ++i) REQUIRE(c.Get("/api/v1/board", wrong)->status == 401);
  auto locked = c.Get("/api/v1/board", wrong);  // the fifth failure
  REQUIRE(locked);
  CHECK(locked->status == 429);
  const int retry = std::stoi("0" + locked->get_header_value("Retry-After"));
  CHECK(retry >= 29);
  CHECK(retry <= 30);
  CHECK(nlohmann::json::parse(locked->body)["error"]["code"] == "too_many_requests");
  // Locked out means locked out: the right token from the same address waits too.
  auto right = c.Get("/api/v1/board", {{"Authorization", "Bearer " + t.admin_token}});
  REQUIRE(right);
  CHECK(right->status == 429);
  CheckSecurityHeaders(*right, true);
  // Public routes stay open.
  CHECK(c.Get("/healthz")->status == 200);
}

TEST_CASE("the rate limiter forgets after its window and lockout, and stays bounded", "[server][security]") {
  using st::server::auth::AuthRateLimiter;
  AuthRateLimiter limiter({3, 10, 20, 4});
  const auto t0 = AuthRateLimiter::Clock::now();
  using std::chrono::seconds;
  CHECK(limiter.record_failure("a", t0) == 0);
  CHECK(limiter.record_failure("a", t0 + seconds(5)) == 0);
  CHECK(limiter.record_failure("a", t0 + seconds(16)) == 0);  // both fell out of the 10 s window
  CHECK(limiter.record_failure("a", t0 + seconds(17)) == 0);
  CHECK(limiter.retry_after_s("a", t0 + seconds(17)) == 0);
  CHECK(limiter.record_failure("a", t0 + seconds(18)) == 20);  // the third within 10 s
  CHECK(limiter.retry_after_s("a", t0 + seconds(28)) == 10);
  CHECK(limiter.retry_after_s("a", t0 + seconds(38)) == 0);
  CHECK(limiter.retry_after_s("b", t0) == 0);
  for (int i = 0; i < 100; ++i) limiter.record_failure("addr" + std::to_string(i), t0 + seconds(40 + i));
  CHECK(limiter.tracked() <= 4);
  CHECK_THROWS_AS(AuthRateLimiter({0, 10, 20, 4}), std::invalid_argument);
}

TEST_CASE("no token secret reaches the logs, the audit trail or the database file", "[server][security]") {
  CaptureStderr captured;
  std::string secret, hash;
  std::filesystem::path dir;
  {
    TestService t;
    dir = t.dir();
    const auto created = t.post("/api/v1/tokens", {{"role", "device"}, {"label", "edge"}});
    REQUIRE(created.status == 201);
    secret = created.body["token"];
    hash = st::server::auth::Sha256Hex(secret);
    t.tokens["edge"] = secret;
    const auto room = t.post("/api/v1/rooms", {{"name", "OR 1"}});
    REQUIRE(room.status == 201);
    st::server::store::Session s;
    s.kind = "training";
    s.task = "peg_transfer";
    s.room_id = room.body["id"];
    const auto session = t.store().create_session(s);
    REQUIRE(t.post("/api/v1/sessions/" + std::to_string(session) + "/start", nlohmann::json::object()).status == 200);
    CHECK(t.post("/api/v1/sessions/" + std::to_string(session) + "/samples", st::testing::SyntheticBatch("P1", 0, 0, 5),
                 "edge").status == 200);
    // A token in the address (the web pages' ?token=) and a wrong token in the header.
    auto c = t.client();
    c.Get(("/api/v1/board?token=" + secret).c_str());
    c.Get("/api/v1/board", {{"Authorization", "Bearer " + secret + "x"}});
    REQUIRE(t.request("DELETE", "/api/v1/tokens/" + std::to_string(created.body["id"].get<long long>()), "admin").status == 200);
    const auto audit = t.get("/api/v1/audit?limit=1000");
    REQUIRE(audit.status == 200);
    REQUIRE(audit.body["entries"].size() >= 4);
    CHECK(audit.text.find(secret) == std::string::npos);
    CHECK(audit.text.find(hash) == std::string::npos);
    CHECK(audit.text.find(t.admin_token) == std::string::npos);
    for (const auto& entry : t.store().list_audit(0, 1000)) {
      CHECK(entry.action.find("st_") == std::string::npos);
      CHECK(entry.target.find(secret) == std::string::npos);
    }
    // At rest, only the hash: neither the database nor its WAL holds a secret.
    const std::string bytes = FileBytes(t.dir() / "test.db") + FileBytes(t.dir() / "test.db-wal");
    CHECK(bytes.find(secret) == std::string::npos);
    CHECK(bytes.find(t.admin_token) == std::string::npos);
    CHECK(bytes.find(hash) != std::string::npos);
  }
  CHECK(captured.text.str().find(secret) == std::string::npos);
  CHECK(captured.text.str().find(hash) == std::string::npos);
}

TEST_CASE("database, WAL, shared-memory and token files are owner-only even under umask 0", "[server][security]") {
  const mode_t old = ::umask(0);
  {
    TestService t;
    ::umask(old);
    // A write so that the WAL and shared-memory files certainly exist.
    REQUIRE(t.post("/api/v1/rooms", {{"name", "OR perms"}}).status == 201);
    const auto owner_only = std::filesystem::perms::owner_read | std::filesystem::perms::owner_write;
    for (const char* file : {"test.db", "test.db-wal", "test.db-shm", "admin.token"}) {
      INFO(file);
      REQUIRE(std::filesystem::exists(t.dir() / file));
      CHECK((std::filesystem::status(t.dir() / file).permissions() & std::filesystem::perms::all) == owner_only);
    }
  }
  ::umask(old);
}

TEST_CASE("string inputs cannot inject SQL: names round-trip, filters are validated, tables survive", "[server][security]") {
  TestService t;
  const std::vector<std::string> attacks = {
      "x'); DROP TABLE session; --", "' OR '1'='1", "\"; DELETE FROM token; --", "Robert'); DROP TABLE trainee;--",
      "1; ATTACH DATABASE '/tmp/pwn.db' AS pwn; --", "%' UNION SELECT sha256_hex FROM token --"};
  std::size_t rooms = t.get("/api/v1/rooms").body["rooms"].size();
  for (const auto& a : attacks) {
    INFO(a);
    const auto room = t.post("/api/v1/rooms", {{"name", a}});
    REQUIRE(room.status == 201);
    CHECK(t.get("/api/v1/rooms/" + std::to_string(room.body["id"].get<long long>())).body["name"] == a);
    const auto trainee = t.post("/api/v1/trainees", {{"name", a}});
    REQUIRE(trainee.status == 201);
    CHECK(t.get("/api/v1/trainees/" + std::to_string(trainee.body["id"].get<long long>())).body["name"] == a);
    CHECK(t.post("/api/v1/procedure-types", {{"name", a}, {"expected_duration_s", 600}}).status == 201);
    CHECK(t.post("/api/v1/tokens", {{"role", "device"}, {"label", a}}).status == 201);
    CHECK(t.post("/api/v1/rooms/" + std::to_string(room.body["id"].get<long long>()) + "/ports", {{"name", a.substr(0, 16)}})
              .status == 201);
    ++rooms;
    // Query strings: refused as bad values, never reaching SQL as text.
    const std::string q = httplib::detail::encode_query_param(a);
    CHECK(t.get("/api/v1/sessions?kind=" + q).status == 400);
    CHECK(t.get("/api/v1/sessions?state=" + q).status == 400);
    CHECK(t.get("/api/v1/sessions?room=" + q).status == 400);
    const auto jobs = t.get("/api/v1/jobs?port=" + q);
    CHECK((jobs.status == 200 || jobs.status == 400));
  }
  // A session to read with an injected format.
  st::server::store::Session s;
  s.kind = "training";
  s.task = "peg_transfer";
  s.room_id = t.get("/api/v1/rooms").body["rooms"][0]["id"];
  const auto session = t.store().create_session(s);
  for (const auto& a : attacks) {
    const auto r = t.get("/api/v1/sessions/" + std::to_string(session) + "/report?format=" +
                         httplib::detail::encode_query_param(a));
    CHECK(r.status >= 400);
    CHECK(r.status < 500);
  }
  CHECK(t.get("/api/v1/rooms").body["rooms"].size() == rooms);
  CHECK(t.get("/api/v1/sessions").status == 200);
  CHECK(t.get("/api/v1/trainees").body["trainees"].size() == attacks.size() + 2);
  CHECK(t.store().list_tokens().size() == attacks.size() + 5);
  CHECK(t.get("/api/v1/board").status == 200);  // the token table and its admin survived
}

TEST_CASE("optional TLS: HTTPS with a self-signed certificate, plain HTTP refused on that port", "[server][security][tls]") {
  const auto dir = std::filesystem::temp_directory_path() / ("st-tls-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  st::testing::WriteSelfSignedCert(dir / "cert.pem", dir / "key.pem");
  st::server::config::ServiceConfig config;
  config.tls_cert = (dir / "cert.pem").string();
  config.tls_key = (dir / "key.pem").string();
  {
    TestService t(config);
    CHECK(t.service().base_url().rfind("https://", 0) == 0);
    httplib::SSLClient c("127.0.0.1", t.port());
    c.set_ca_cert_path((dir / "cert.pem").c_str());
    c.enable_server_certificate_verification(true);
    auto r = c.Get("/api/v1/board", {{"Authorization", "Bearer " + t.admin_token}});
    REQUIRE(r);
    CHECK(r->status == 200);
    CheckSecurityHeaders(*r, true);
    CHECK(c.Get("/api/v1/board")->status == 401);
    httplib::Client plain("127.0.0.1", t.port());
    plain.set_read_timeout(2, 0);
    auto p = plain.Get("/healthz");
    CHECK((!p || p->status >= 400));
  }
  SECTION("a key that does not match the certificate is refused with a clear error") {
    st::testing::WriteSelfSignedCert(dir / "other.pem", dir / "other-key.pem");
    config.tls_key = (dir / "other-key.pem").string();
    config.db_path = (dir / "mismatch.db").string();
    config.listen = "127.0.0.1:0";
    st::server::api::Service service(config);
    CHECK_THROWS_WITH(service.start(), Catch::Contains("does not match"));
  }
  std::filesystem::remove_all(dir);
}
