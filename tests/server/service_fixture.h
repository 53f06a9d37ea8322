// A running service on a loopback port for integration tests: a fresh database in a temporary folder,
// one token per role, and small helpers for JSON requests.
#pragma once
#include "server/api/service.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "server/auth/tokens.h"

namespace st::testing {

struct JsonReply {
  int status = 0;
  nlohmann::json body;
  std::string text;
  std::string content_type;
};

class TestService {
 public:
  explicit TestService(server::config::ServiceConfig config = {}, server::api::ServiceParts parts = {}) {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("st-service-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
    config.db_path = (dir_ / "test.db").string();
    config.listen = "127.0.0.1:0";
    service_ = std::make_unique<server::api::Service>(config, std::move(parts));
    service_->start();
    admin_token = ReadFile(dir_ / "admin.token");
    trainee_id = service_->store().create_trainee("Test Trainee", "novice");
    other_trainee_id = service_->store().create_trainee("Other Trainee", "novice");
    using server::auth::Role;
    tokens["admin"] = admin_token;
    tokens["coordinator"] = server::auth::CreateToken(service_->store(), Role::kCoordinator, std::nullopt, "test");
    tokens["instructor"] = server::auth::CreateToken(service_->store(), Role::kInstructor, std::nullopt, "test");
    tokens["trainee"] = server::auth::CreateToken(service_->store(), Role::kTrainee, trainee_id, "test");
    tokens["device"] = server::auth::CreateToken(service_->store(), Role::kDevice, std::nullopt, "test");
  }
  ~TestService() {
    service_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  server::api::Service& service() { return *service_; }
  server::store::Store& store() { return service_->store(); }
  const std::filesystem::path& dir() const { return dir_; }
  int port() const { return service_->port(); }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", service_->port());
    c.set_read_timeout(10, 0);
    c.set_tcp_nodelay(true);
    return c;
  }

  // role "" sends no token.
  JsonReply request(const std::string& method, const std::string& path, const std::string& role,
                    const std::string& body = "", const std::string& content_type = "application/json") const {
    auto c = client();
    httplib::Headers headers;
    if (!role.empty()) headers.emplace("Authorization", "Bearer " + tokens.at(role));
    auto r = method == "GET"    ? c.Get(path.c_str(), headers)
             : method == "POST" ? c.Post(path.c_str(), headers, body, content_type.c_str())
                                : c.Delete(path.c_str(), headers);
    JsonReply out;
    if (!r) return out;
    out.status = r->status;
    out.text = r->body;
    out.content_type = r->get_header_value("Content-Type");
    out.body = nlohmann::json::parse(r->body, nullptr, false);
    return out;
  }
  JsonReply get(const std::string& path, const std::string& role = "admin") const { return request("GET", path, role); }
  JsonReply post(const std::string& path, const nlohmann::json& body, const std::string& role = "admin") const {
    return request("POST", path, role, body.dump());
  }

  std::string admin_token;
  std::map<std::string, std::string> tokens;
  std::int64_t trainee_id = 0, other_trainee_id = 0;

  static std::string ReadFile(const std::filesystem::path& p) {
    std::FILE* f = std::fopen(p.c_str(), "rb");
    std::string s;
    if (!f) return s;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
    std::fclose(f);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<server::api::Service> service_;
};

// A smooth synthetic tool path for one port: samples at 30 Hz from t0_s, the instrument present from
// the first sample, the tip moving on a circle of radius_mm at 0.5 Hz (path length known in closed form).
inline nlohmann::json SyntheticBatch(const std::string& port, std::int64_t seq, double t0_s, int samples,
                                     const std::string& code = "red+blue", double radius_mm = 50.0) {
  nlohmann::json list = nlohmann::json::array();
  for (int i = 0; i < samples; ++i) {
    const double t = t0_s + i / 30.0;
    const double a = 2 * M_PI * 0.5 * t;
    list.push_back({{"t_s", t},
                    {"instrument", code},
                    {"insertion_mm", 120.0},
                    {"tilt_deg", 10.0},
                    {"roll_deg", 30.0},
                    {"tip_mm", {radius_mm * std::cos(a), radius_mm * std::sin(a), 1500.0}},
                    {"confidence", 0.95}});
  }
  return {{"port", port},
          {"seq", seq},
          {"poses", {{{"t_s", t0_s}, {"position_mm", {0, 0, 0}}, {"quaternion_wxyz", {1, 0, 0, 0}}, {"rms_px", 0.2}}}},
          {"samples", list}};
}

}  // namespace st::testing
