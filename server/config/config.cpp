#include "server/config/config.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>

namespace st::server::config {

std::string ServiceConfig::Check() const {
  if (db_path.empty()) return "db must not be empty";
  try {
    ParseListen(listen);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  if (max_json_bytes < 1024) return "max_json_bytes must be >= 1024";
  if (max_upload_bytes < max_json_bytes) return "max_upload_bytes must be >= max_json_bytes";
  if (http_threads < 4 || http_threads > 4096) return "http_threads must be within 4..4096";
  if (sse_queue < 1) return "sse_queue must be >= 1";
  if (keep_alive_s < 1) return "keep_alive_s must be >= 1";
  if (tls_cert.empty() != tls_key.empty()) return "tls_cert and tls_key must be given together";
  if (auth_max_failures < 1) return "auth_max_failures must be >= 1";
  if (auth_window_s < 1) return "auth_window_s must be >= 1";
  if (auth_lockout_s < 1) return "auth_lockout_s must be >= 1";
  return "";
}

ListenAddress ParseListen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw std::invalid_argument("listen must be HOST:PORT, got '" + listen + "'");
  ListenAddress out;
  out.host = listen.substr(0, colon);
  const std::string port = listen.substr(colon + 1);
  std::size_t used = 0;
  try {
    out.port = std::stoi(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != port.size() || out.port < 0 || out.port > 65535)
    throw std::invalid_argument("listen port must be 0..65535, got '" + port + "'");
  return out;
}

ServiceConfig LoadConfigFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read config file " + file.string());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number beyond double
    throw std::runtime_error("config file " + file.string() + " is not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error("config file " + file.string() + " must hold a JSON object");
  ServiceConfig c;
  for (const auto& item : j.items()) {
    // Named copies, not a structured binding: the lambda below captures the key (clang 14, which builds
    // the fuzz targets, cannot capture bindings).
    const std::string key = item.key();
    const nlohmann::json& v = item.value();
    auto fail = [&](const std::string& what) {
      throw std::runtime_error("config file " + file.string() + ": '" + key + "' " + what);
    };
    if (key == "db" || key == "listen") {
      if (!v.is_string()) fail("must be a string");
      (key == "db" ? c.db_path : c.listen) = v.get<std::string>();
    } else if (key == "max_json_bytes" || key == "max_upload_bytes") {
      if (!v.is_number_unsigned()) fail("must be a positive integer");
      (key == "max_json_bytes" ? c.max_json_bytes : c.max_upload_bytes) = v.get<std::size_t>();
    } else if (key == "http_threads" || key == "sse_queue" || key == "keep_alive_s" || key == "auth_max_failures" ||
               key == "auth_window_s" || key == "auth_lockout_s") {
      if (!v.is_number_integer()) fail("must be an integer");
      int& field = key == "http_threads"        ? c.http_threads
                   : key == "sse_queue"         ? c.sse_queue
                   : key == "keep_alive_s"      ? c.keep_alive_s
                   : key == "auth_max_failures" ? c.auth_max_failures
                   : key == "auth_window_s"     ? c.auth_window_s
                                                : c.auth_lockout_s;
      field = v.get<int>();
    } else if (key == "web_root") {
      if (!v.is_string()) fail("must be a string");
      std::filesystem::path f = v.get<std::string>();
      if (!f.empty() && f.is_relative()) f = file.parent_path() / f;  // relative to the config file
      c.web_root = f.string();
    } else if (key == "tls_cert" || key == "tls_key") {
      if (!v.is_string() || v.get<std::string>().empty()) fail("must be a file path");
      std::filesystem::path f = v.get<std::string>();
      if (f.is_relative()) f = file.parent_path() / f;
      (key == "tls_cert" ? c.tls_cert : c.tls_key) = f.string();
    } else if (key == "cohorts" || key == "procedure_models") {
      if (!v.is_object()) fail("must be an object of name -> file");
      for (const auto& [name, file_v] : v.items()) {
        if (!file_v.is_string()) fail("must map names to file paths");
        std::filesystem::path f = file_v.get<std::string>();
        if (f.is_relative()) f = file.parent_path() / f;  // relative to the config file
        (key == "cohorts" ? c.cohort_files : c.procedure_model_files)[name] = f.string();
      }
    } else {
      fail("is not a setting (cohorts, procedure_models, db, listen, max_json_bytes, max_upload_bytes, http_threads, sse_queue, "
           "keep_alive_s, web_root, tls_cert, tls_key, auth_max_failures, auth_window_s, auth_lockout_s)");
    }
  }
  if (const auto why = c.Check(); !why.empty()) throw std::runtime_error("config file " + file.string() + ": " + why);
  return c;
}

}  // namespace st::server::config
