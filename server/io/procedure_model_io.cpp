#include "server/io/procedure_model_io.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "server/embedded.h"

namespace st::server {

using nlohmann::json;

namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& field, const std::string& what) {
  throw std::invalid_argument(source + ": " + field + " " + what);
}

double Number(const json& j, const char* key, const std::string& source, const std::string& where,
              std::optional<double> fallback = std::nullopt) {
  if (!j.contains(key)) {
    if (fallback) return *fallback;
    Fail(source, where + key, "is missing");
  }
  if (!j[key].is_number()) Fail(source, where + key, "must be a number");
  return j[key].get<double>();
}

analytics::LogNormal Law(const json& j, const char* key, const std::string& source, const std::string& where,
                         std::optional<analytics::LogNormal> fallback = std::nullopt) {
  if (!j.contains(key)) {
    if (fallback) return *fallback;
    Fail(source, where + key, "is missing");
  }
  if (!j[key].is_object()) Fail(source, where + key, "must be an object with log_mean and log_sd");
  const std::string w = where + key + ".";
  return {Number(j[key], "log_mean", source, w), Number(j[key], "log_sd", source, w)};
}

json ParseObject(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number beyond double
    throw std::invalid_argument(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) Fail(source, "the document", "must be a JSON object");
  return j;
}

std::string ReadText(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open " + what + " " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json LawJson(const analytics::LogNormal& l) { return {{"log_mean", l.log_mean}, {"log_sd", l.log_sd}}; }

}  // namespace

analytics::ProcedureModel ParseProcedureModel(const std::string& text, const std::string& source) {
  const json j = ParseObject(text, source);
  analytics::ProcedureModel m;
  if (!j.contains("name") || !j["name"].is_string()) Fail(source, "name", "must be a string");
  m.name = j["name"].get<std::string>();
  if (j.contains("source") && j["source"].is_string()) m.source = j["source"].get<std::string>();
  m.procedure_effect_sd = Number(j, "procedure_effect_sd", source, "", 0.0);
  m.total = Law(j, "total", source, "");
  m.mean_total_s = Number(j, "mean_total_s", source, "", m.total.Mean());
  m.lead_in = Law(j, "lead_in", source, "", m.lead_in);
  m.lead_in_presence = Number(j, "lead_in_presence", source, "", 0.0);
  if (!j.contains("phases") || !j["phases"].is_array()) Fail(source, "phases", "must be an array");
  for (std::size_t i = 0; i < j["phases"].size(); ++i) {
    const json& p = j["phases"][i];
    const std::string where = "phases[" + std::to_string(i) + "].";
    if (!p.is_object()) Fail(source, where, "must be an object");
    analytics::PhaseModel ph;
    if (!p.contains("name") || !p["name"].is_string()) Fail(source, where + "name", "must be a string");
    ph.name = p["name"].get<std::string>();
    ph.duration = Law(p, "duration", source, where);
    ph.presence = Number(p, "presence", source, where, 1.0);
    ph.gap = Law(p, "gap", source, where, analytics::LogNormal{3.0, 1.0});
    ph.gap_presence = Number(p, "gap_presence", source, where, 0.0);
    if (p.contains("signature")) {
      if (!p["signature"].is_object()) Fail(source, where + "signature", "must be an object of type: probability");
      for (const auto& [type, prob] : p["signature"].items()) {
        if (!prob.is_number()) Fail(source, where + "signature." + type, "must be a number");
        ph.signature[type] = prob.get<double>();
      }
    }
    m.phases.push_back(std::move(ph));
  }
  if (const auto e = m.Check(); !e.empty()) throw std::invalid_argument(source + ": " + e);
  return m;
}

analytics::ProcedureModel ReadProcedureModel(const std::filesystem::path& path) {
  return ParseProcedureModel(ReadText(path, "procedure model"), path.string());
}

std::string ProcedureModelToJson(const analytics::ProcedureModel& m) {
  json j;
  j["name"] = m.name;
  j["source"] = m.source;
  j["procedure_effect_sd"] = m.procedure_effect_sd;
  j["total"] = LawJson(m.total);
  j["mean_total_s"] = m.mean_total_s;
  if (m.lead_in_presence > 0) {
    j["lead_in"] = LawJson(m.lead_in);
    j["lead_in_presence"] = m.lead_in_presence;
  }
  j["phases"] = json::array();
  for (const auto& p : m.phases) {
    json pj = {{"name", p.name}, {"duration", LawJson(p.duration)}, {"presence", p.presence},
               {"gap", LawJson(p.gap)}, {"gap_presence", p.gap_presence}, {"signature", json::object()}};
    for (const auto& [type, prob] : p.signature) pj["signature"][type] = prob;
    j["phases"].push_back(pj);
  }
  return j.dump(2) + "\n";
}

void WriteProcedureModel(const analytics::ProcedureModel& model, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument("cannot write " + path.string());
  out << ProcedureModelToJson(model);
  if (!out) throw std::runtime_error("failed writing " + path.string());
}

namespace {

Eigen::Vector3d Point(const json& j, const char* key, const std::string& source, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3 || !j[key][0].is_number() ||
      !j[key][1].is_number() || !j[key][2].is_number())
    Fail(source, where + key, "must be an array of three numbers (mm)");
  return {j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>()};
}

}  // namespace

analytics::SafetyRules ParseSafetyRules(const std::string& text, const std::string& source) {
  const json j = ParseObject(text, source);
  analytics::SafetyRules r;
  if (j.contains("zones")) {
    if (!j["zones"].is_array()) Fail(source, "zones", "must be an array");
    for (std::size_t i = 0; i < j["zones"].size(); ++i) {
      const json& z = j["zones"][i];
      const std::string where = "zones[" + std::to_string(i) + "].";
      analytics::NoFlyZone zone;
      if (!z.is_object() || !z.contains("name") || !z["name"].is_string()) Fail(source, where + "name", "must be a string");
      zone.name = z["name"].get<std::string>();
      if (z.contains("box")) {
        zone.kind = analytics::NoFlyZone::Kind::kBox;
        zone.a_mm = Point(z["box"], "min_mm", source, where + "box.");
        zone.b_mm = Point(z["box"], "max_mm", source, where + "box.");
      } else if (z.contains("sphere")) {
        zone.kind = analytics::NoFlyZone::Kind::kSphere;
        zone.a_mm = Point(z["sphere"], "centre_mm", source, where + "sphere.");
        zone.radius_mm = Number(z["sphere"], "radius_mm", source, where + "sphere.");
      } else if (z.contains("half_space")) {
        zone.kind = analytics::NoFlyZone::Kind::kHalfSpace;
        zone.a_mm = Point(z["half_space"], "point_mm", source, where + "half_space.");
        zone.b_mm = Point(z["half_space"], "normal_mm", source, where + "half_space.");
      } else {
        Fail(source, where.substr(0, where.size() - 1), "needs one of box, sphere, half_space");
      }
      r.zones.push_back(zone);
    }
  }
  if (j.contains("idle_types")) {
    if (!j["idle_types"].is_array()) Fail(source, "idle_types", "must be an array of type names");
    r.idle_types.clear();
    for (const auto& t : j["idle_types"]) {
      if (!t.is_string()) Fail(source, "idle_types", "must be an array of type names");
      r.idle_types.insert(t.get<std::string>());
    }
  }
  r.idle_limit_s = Number(j, "idle_limit_s", source, "", r.idle_limit_s);
  r.idle_radius_mm = Number(j, "idle_radius_mm", source, "", r.idle_radius_mm);
  r.max_tip_speed_mm_s = Number(j, "max_tip_speed_mm_s", source, "", r.max_tip_speed_mm_s);
  r.speed_window_s = Number(j, "speed_window_s", source, "", r.speed_window_s);
  if (const auto e = r.Check(); !e.empty()) throw std::invalid_argument(source + ": " + e);
  return r;
}

analytics::SafetyRules ReadSafetyRules(const std::filesystem::path& path) {
  return ParseSafetyRules(ReadText(path, "safety rules"), path.string());
}

json EventToJson(const analytics::TimelineEvent& e) {
  return {{"t_s", e.t_us / 1e6}, {"kind", analytics::ToString(e.kind)}, {"port", e.port}, {"instrument", e.instrument},
          {"type", e.type}, {"previous", e.previous}, {"confidence", e.confidence}};
}

json AlertToJson(const analytics::Alert& a) {
  return {{"t_s", a.t_us / 1e6}, {"rule", a.rule}, {"port", a.port}, {"instrument", a.instrument},
          {"value", a.value}, {"detail", a.detail}};
}

json PredictionToJson(const analytics::Prediction& p) {
  return {{"t_s", p.t_us / 1e6}, {"phase", p.phase_name}, {"confidence", p.confidence},
          {"elapsed_in_phase_s", p.elapsed_in_phase_s}, {"elapsed_s", p.elapsed_total_s},
          {"remaining_s", p.remaining.median_s}, {"remaining_low_s", p.remaining.low_s},
          {"remaining_high_s", p.remaining.high_s}, {"predicted_end_t_s", p.predicted_end_us / 1e6},
          {"end_low_t_s", p.end_low_us / 1e6}, {"end_high_t_s", p.end_high_us / 1e6}};
}

analytics::ProcedureModel DefaultCholecystectomyModel() {
  const auto text = embedded_file("procedure_cholecystectomy.json");
  if (!text) throw std::logic_error("procedure_cholecystectomy.json is not embedded in this build");
  return ParseProcedureModel(std::string(*text), "embedded procedure_cholecystectomy.json");
}

}  // namespace st::server
