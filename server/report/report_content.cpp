#include "server/report/report_content.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analytics/metrics/metric_catalog.h"

namespace st::server::report {

namespace {

std::optional<double> NumberAt(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

std::string TextAt(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return "";
  return j[key].get<std::string>();
}

std::string LevelName(const std::string& code) {
  if (code == "N") return "novice";
  if (code == "I") return "intermediate";
  if (code == "E") return "expert";
  return code;
}

// key=value pairs of a detail object, leaving out what the other columns already say.
std::string DetailText(const std::string& json_text) {
  const auto j = nlohmann::json::parse(json_text, nullptr, false);
  if (!j.is_object()) return "";
  std::string out;
  for (const auto& [key, value] : j.items()) {
    if (key == "t_s" || key == "t_us" || key == "port" || key == "kind" || key == "code" || key == "rule") continue;
    std::string v;
    if (value.is_number()) v = FormatValue(value.get<double>());
    else if (value.is_string()) v = value.get<std::string>();
    else if (value.is_null()) continue;
    if (v.empty()) continue;
    else v = value.dump();
    out += (out.empty() ? "" : ", ") + key + "=" + v;
  }
  return out;
}

}  // namespace

std::string FormatValue(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  const double a = std::fabs(v);
  if (a == 0) return "0";
  if (a < 1e7 && v == std::round(v)) {  // counts and whole numbers without decimals
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  if (a >= 1e7 || a < 1e-4) std::snprintf(buf, sizeof buf, "%.3g", v);
  else if (a >= 1000) std::snprintf(buf, sizeof buf, "%.0f", v);
  else if (a >= 100) std::snprintf(buf, sizeof buf, "%.1f", v);
  else if (a >= 1) std::snprintf(buf, sizeof buf, "%.2f", v);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string FormatClock(double t_s) {
  if (!std::isfinite(t_s)) return "-";
  const bool negative = t_s < 0;
  const long long tenths = std::llround(std::fabs(t_s) * 10);
  const long long h = tenths / 36000, m = tenths / 600 % 60, s = tenths / 10 % 60, d = tenths % 10;
  char buf[48];
  if (h > 0) std::snprintf(buf, sizeof buf, "%s%lld:%02lld:%02lld.%lld", negative ? "-" : "", h, m, s, d);
  else std::snprintf(buf, sizeof buf, "%s%lld:%02lld.%lld", negative ? "-" : "", m, s, d);
  return buf;
}

std::string FormatWallClock(const std::string& iso) {
  // "2026-12-13T17:16:26.626Z" -> "2026-12-13 17:16:26 UTC"; anything else as it is.
  if (iso.size() < 19 || iso[10] != 'T' || iso.back() != 'Z') return iso;
  return iso.substr(0, 10) + " " + iso.substr(11, 8) + " UTC";
}

std::vector<Field> TitleFields(const SessionReport& r) {
  std::vector<Field> f;
  if (r.session.kind == "training") {
    f.push_back({"Trainee", r.trainee ? r.trainee->name + " (enrolled as " + r.trainee->level + ")" : "not recorded"});
    f.push_back({"Task", r.subject()});
  } else {
    f.push_back({"Procedure", r.subject().empty() ? "not recorded" : r.subject()});
    if (r.trainee) f.push_back({"Trainee", r.trainee->name + " (enrolled as " + r.trainee->level + ")"});
  }
  std::string ports;
  for (const auto& p : r.ports) ports += (ports.empty() ? "" : ", ") + p.name;
  std::string used;
  for (const auto& s : r.series.instruments)
    if (used.find(s.port) == std::string::npos) used += (used.empty() ? "" : ", ") + s.port;
  f.push_back({"Room", (r.room ? r.room->name : "room " + std::to_string(r.session.room_id)) +
                           (ports.empty() ? "" : " (ports " + ports + ")")});
  f.push_back({"Tracked ports", used.empty() ? "none" : used});
  f.push_back({"State", store::ToString(r.session.state)});
  f.push_back({"Started", r.session.started_at ? FormatWallClock(*r.session.started_at) : "not started"});
  f.push_back({"Stopped", r.session.stopped_at ? FormatWallClock(*r.session.stopped_at) : "not stopped"});
  f.push_back({"Tracked time", FormatClock(r.duration_s()) + " (" + std::to_string(r.samples.size()) + " samples)"});
  f.push_back({"Report generated", FormatWallClock(r.generated_at)});
  return f;
}

std::optional<ScoreCard> MakeScoreCard(const SessionReport& r) {
  if (!r.score.is_object()) return std::nullopt;
  ScoreCard c;
  c.score = NumberAt(r.score, "score");
  c.method = TextAt(r.score, "method");
  if (c.method == "cohort") {
    c.explanation = "Expected skill against the '" + TextAt(r.score, "cohort") +
                    "' cohort: 0 = novice, 50 = intermediate, 100 = expert (50 P(I) + 100 P(E)).";
  } else if (c.method == "basic_time_path") {
    c.explanation = "Basic score from time and path length against fixed references (no skill cohort for this task).";
  } else {
    c.explanation = c.method.empty() ? "Score method not recorded." : "Score method: " + c.method + ".";
  }
  if (const std::string note = TextAt(r.score, "note"); !note.empty()) c.explanation += " " + note + ".";
  c.no_level = r.session.kind == "training"
                   ? "No skill level: a level and what to practise need a cohort of scored trials for this task "
                     "(smart-trocar cohort build)."
                   : "No skill level: procedures are not skill-scored; the number is the basic time and path score.";
  if (r.score.contains("skill") && r.score["skill"].is_object()) {
    c.no_level.clear();
    const auto& skill = r.score["skill"];
    c.level = LevelName(TextAt(skill, "level"));
    if (skill.contains("probabilities") && skill["probabilities"].is_object()) {
      const auto& p = skill["probabilities"];
      c.probabilities = {NumberAt(p, "N"), NumberAt(p, "I"), NumberAt(p, "E")};
    }
    for (const auto& p : skill.value("practice", nlohmann::json::array())) {
      if (c.practice.size() == 3) break;
      const std::string name = TextAt(p, "metric");
      const auto* info = analytics::FindMetric(name);
      c.practice.push_back({info ? info->label : name, TextAt(p, "advice"), NumberAt(p, "behind_sd").value_or(0.0)});
    }
  }
  return c;
}

std::vector<MetricRow> MetricRows(const SessionReport& r) {
  std::vector<MetricRow> rows;
  if (!r.metrics.is_object() || !r.metrics.contains("engine") || !r.metrics["engine"].is_object()) return rows;
  const auto summary = r.metrics["engine"].value("summary", nlohmann::json::object());
  nlohmann::json compared = nlohmann::json::object();
  if (r.score.is_object() && r.score.contains("skill") && r.score["skill"].is_object())
    compared = r.score["skill"].value("metrics", nlohmann::json::object());
  for (const auto& info : analytics::MetricCatalog()) {
    const auto v = NumberAt(summary, info.name.c_str());
    if (!v) continue;
    MetricRow row{info.name, info.label, info.unit, *v, std::nullopt, std::nullopt, std::nullopt, std::nullopt,
                  info.better == analytics::Better::kLower, info.better == analytics::Better::kHigher};
    if (compared.contains(info.name)) {
      const auto& m = compared[info.name];
      row.expert_mean = NumberAt(m, "expert_mean");
      row.expert_sd = NumberAt(m, "expert_sd");
      row.percentile = NumberAt(m, "percentile");
      if (row.percentile && row.lower_is_better) row.ahead_of_experts_pct = 100.0 - *row.percentile;
      if (row.percentile && row.higher_is_better) row.ahead_of_experts_pct = *row.percentile;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string MetricsError(const SessionReport& r) {
  const std::string error = TextAt(r.metrics, "engine_error");
  return error.empty() ? "" : "The metrics engine could not analyse this session: " + error;
}

std::vector<InstrumentRow> InstrumentRows(const SessionReport& r) {
  std::vector<InstrumentRow> rows;
  if (!r.metrics.is_object() || !r.metrics.contains("engine") || !r.metrics["engine"].is_object()) return rows;
  const auto& list = r.metrics["engine"].contains("instruments") ? r.metrics["engine"]["instruments"] : nlohmann::json();
  if (!list.is_array()) return rows;
  for (const auto& i : list) {
    const std::string port = TextAt(i, "port"), code = TextAt(i, "code");
    std::string name = TextAt(i, "instrument");
    if (const auto it = r.instruments.find(code); it != r.instruments.end()) name = it->second.name;
    const bool named = !name.empty() && name != code;
    const auto num = [&](const char* key) { return NumberAt(i, key).value_or(NAN); };
    rows.push_back({port + " " + (named ? name + " (" + code + ")" : code), num("present_time_s"), num("path_length_mm"),
                    num("mean_speed_mm_s"), num("economy_of_motion"), num("idle_time_s"), num("submovements")});
  }
  return rows;
}

std::vector<EventLine> EventLines(const SessionReport& r) {
  std::vector<EventLine> lines;
  for (const auto& e : r.events) {
    std::string what = e.kind;
    if (e.kind == "phase") {
      const auto detail = nlohmann::json::parse(e.detail_json, nullptr, false);
      if (const std::string phase = TextAt(detail, "phase"); !phase.empty()) {
        lines.push_back({static_cast<double>(e.t_us) * 1e-6, e.port, "phase: " + phase, ""});
        continue;
      }
    }
    if (!e.code.empty()) {
      const auto it = r.instruments.find(e.code);
      what += " " + (it != r.instruments.end() ? it->second.name + " (" + e.code + ")" : e.code);
    }
    lines.push_back({static_cast<double>(e.t_us) * 1e-6, e.port, what, DetailText(e.detail_json)});
  }
  for (const auto& a : r.alerts)
    lines.push_back({static_cast<double>(a.t_us) * 1e-6, a.port, "ALERT " + a.rule + " = " + FormatValue(a.value),
                     DetailText(a.detail_json)});
  std::stable_sort(lines.begin(), lines.end(), [](const EventLine& a, const EventLine& b) { return a.t_s < b.t_s; });
  return lines;
}

}  // namespace st::server::report
