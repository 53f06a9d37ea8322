// A validator of the OpenAPI subset schema/openapi.yaml uses (type, nullable, required, properties,
// items, enum, $ref), so that tests can check live responses against the spec the server embeds.
#pragma once
#include <nlohmann/json.hpp>

#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include "server/embedded.h"

namespace st::testing {

// The embedded spec: comment lines first, then JSON.
inline const nlohmann::json& OpenApiSpec() {
  static const nlohmann::json spec = [] {
    const auto text = st::embedded_file("openapi.yaml");
    if (!text) throw std::runtime_error("schema/openapi.yaml is not embedded");
    std::istringstream in{std::string(*text)};
    std::string line, json;
    while (std::getline(in, line))
      if (line.rfind("#", 0) != 0) json += line + "\n";
    return nlohmann::json::parse(json);
  }();
  return spec;
}

// Empty when value matches schema, else the first mismatch with its JSON pointer.
inline std::string ValidateSchema(const nlohmann::json& schema, const nlohmann::json& value, const std::string& at = "") {
  // "nullable" beside a $ref is read as "this reference or null" (the spec's one liberty with 3.0).
  if (value.is_null() && schema.value("nullable", false)) return "";
  if (schema.contains("$ref")) {
    const std::string ref = schema["$ref"];
    const std::string prefix = "#/components/schemas/";
    if (ref.rfind(prefix, 0) != 0) return at + ": unsupported $ref " + ref;
    return ValidateSchema(OpenApiSpec()["components"]["schemas"].at(ref.substr(prefix.size())), value, at);
  }
  if (value.is_null()) return schema.value("nullable", false) ? "" : at + ": null where not nullable";
  const std::string type = schema.value("type", "");
  const std::string where = at.empty() ? "/" : at;
  if (type == "object" && !value.is_object()) return where + ": expected object";
  if (type == "array" && !value.is_array()) return where + ": expected array";
  if (type == "string" && !value.is_string()) return where + ": expected string";
  if (type == "integer" && !value.is_number_integer()) return where + ": expected integer";
  if (type == "number" && !value.is_number()) return where + ": expected number";
  if (type == "boolean" && !value.is_boolean()) return where + ": expected boolean";
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == value;
    if (!found) return where + ": " + value.dump() + " not in enum";
  }
  if (type == "object") {
    const nlohmann::json required = schema.value("required", nlohmann::json::array());
    const nlohmann::json properties = schema.value("properties", nlohmann::json::object());
    for (const auto& key : required)
      if (!value.contains(key.get<std::string>())) return where + ": missing required " + key.get<std::string>();
    for (const auto& [key, sub] : properties.items())
      if (value.contains(key))
        if (auto e = ValidateSchema(sub, value[key], at + "/" + key); !e.empty()) return e;
  }
  if (type == "array" && schema.contains("items"))
    for (std::size_t i = 0; i < value.size(); ++i)
      if (auto e = ValidateSchema(schema["items"], value[i], at + "/" + std::to_string(i)); !e.empty()) return e;
  return "";
}

// The spec's operation for a concrete request path ("/api/v1/sessions/7/score" matches
// "/api/v1/sessions/{id}/score"); nothing when the spec has no such route.
inline std::optional<nlohmann::json> SpecOperation(const std::string& method, const std::string& path,
                                                   std::string* template_out = nullptr) {
  std::string m = method;
  for (auto& c : m) c = static_cast<char>(std::tolower(c));
  const std::string bare = path.substr(0, path.find('?'));
  for (const auto& [tmpl, ops] : OpenApiSpec()["paths"].items()) {
    const std::string rx = std::regex_replace(tmpl, std::regex("\\{[^}]+\\}"), "[0-9]+");
    if (std::regex_match(bare, std::regex(rx)) && ops.contains(m)) {
      if (template_out) *template_out = tmpl;
      return ops[m];
    }
  }
  return std::nullopt;
}

// Checks a response against the spec: the status is documented and a JSON body matches its schema.
inline std::string ValidateResponse(const std::string& method, const std::string& path, int status,
                                    const nlohmann::json& body) {
  const auto op = SpecOperation(method, path);
  if (!op) return method + " " + path + ": not in the spec";
  const auto& responses = (*op)["responses"];
  const std::string code = std::to_string(status);
  if (!responses.contains(code)) return method + " " + path + ": status " + code + " not documented";
  const auto& r = responses[code];
  if (!r.contains("content")) return "";
  if (!r["content"].contains("application/json")) return "";
  const auto e = ValidateSchema(r["content"]["application/json"]["schema"], body);
  return e.empty() ? "" : method + " " + path + " " + code + ": " + e;
}

}  // namespace st::testing
