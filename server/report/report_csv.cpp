#include "server/report/report_csv.h"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <cctype>

namespace st::server::report {

namespace {

bool IsSectionLine(const std::string& line) {
  if (line.size() < 3 || line.front() != '[' || line.back() != ']') return false;
  for (std::size_t i = 1; i + 1 < line.size(); ++i)
    if (!(std::islower(static_cast<unsigned char>(line[i])) || line[i] == '_')) return false;
  return true;
}

// The shortest text that reads back to the same double; empty for unknown (NaN) values.
std::string Num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

// Seconds with six decimals from integer microseconds, exactly.
std::string Seconds(std::int64_t t_us) {
  const std::uint64_t a = t_us < 0 ? 0 - static_cast<std::uint64_t>(t_us) : static_cast<std::uint64_t>(t_us);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%s%llu.%06llu", t_us < 0 ? "-" : "", static_cast<unsigned long long>(a / 1000000),
                static_cast<unsigned long long>(a % 1000000));
  return buf;
}

// The member of an object, or null (a reference that outlives the call, unlike json::value()).
const nlohmann::json& Member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

std::string Quoted(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string NoComma(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r') c = ';';
  return s;
}

std::string JsonText(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return Num(v.get<double>());
  if (v.is_null()) return "";
  return v.dump();
}

void Row(std::ostream& out, std::initializer_list<std::string> fields) {
  bool first = true;
  for (const auto& f : fields) {
    if (!first) out << ',';
    out << Quoted(f);
    first = false;
  }
  out << '\n';
}

void MetricRows(std::ostream& out, const std::string& scope, const nlohmann::json& values, const nlohmann::json& units) {
  if (!values.is_object()) return;
  for (const auto& [name, value] : values.items()) {
    if (!value.is_number() && !value.is_null()) continue;
    const std::string unit = units.is_object() && units.contains(name) && units[name].is_string() ? units[name].get<std::string>() : "";
    Row(out, {scope, name, JsonText(value), unit});
  }
}

void SamplesSection(std::ostream& out, const SessionReport& r) {
  out << "[samples]\n";
  WriteToolCsvHeader(out);
  long long frame = -1;
  std::int64_t last_t = 0;
  for (const auto& s : r.samples) {
    if (frame < 0 || s.t_us != last_t) ++frame, last_t = s.t_us;
    out << frame << ',' << Seconds(s.t_us) << ',' << NoComma(s.port) << ',' << NoComma(s.code) << ','
        << NoComma(s.instrument) << ',' << Num(s.insertion_mm) << ',' << Num(s.tilt_deg) << ',' << Num(s.roll_deg) << ','
        << Num(s.tip_in_room_mm.x()) << ',' << Num(s.tip_in_room_mm.y()) << ',' << Num(s.tip_in_room_mm.z()) << ','
        << Num(s.confidence) << '\n';
  }
  out << '\n';
}

void MetricsSection(std::ostream& out, const SessionReport& r) {
  out << "[metrics]\n";
  Row(out, {"scope", "name", "value", "unit"});
  const nlohmann::json& m = r.metrics;
  if (m.is_object()) {
    const nlohmann::json& e = Member(m, "engine");
    const nlohmann::json& units = Member(e, "units");
    MetricRows(out, "session", Member(e, "summary"), units);
    const nlohmann::json& instruments = Member(e, "instruments");
    if (instruments.is_array())
      for (const auto& i : instruments)
        MetricRows(out, "port " + JsonText(Member(i, "port")) + " " + JsonText(Member(i, "code")), i, units);
    MetricRows(out, "bimanual", Member(e, "bimanual"), units);
    const nlohmann::json& ports = Member(m, "ports");
    if (ports.is_object())
      for (const auto& [port, values] : ports.items()) MetricRows(out, "occupancy " + port, values, nullptr);
    for (const char* key : {"duration_s", "samples", "path_length_mm"})
      if (m.contains(key) && m[key].is_number()) Row(out, {"occupancy", key, JsonText(m[key]), ""});
  }
  out << '\n';
}

void ScoreSection(std::ostream& out, const SessionReport& r) {
  out << "[score]\n";
  Row(out, {"name", "value"});
  const nlohmann::json& s = r.score;
  if (s.is_object()) {
    for (const char* key : {"score", "method", "cohort", "note"})
      if (s.contains(key)) Row(out, {key, JsonText(s[key])});
    if (s.contains("skill") && s["skill"].is_object()) {
      const auto& k = s["skill"];
      Row(out, {"level", JsonText(Member(k, "level"))});
      const nlohmann::json& probabilities = Member(k, "probabilities");
      if (probabilities.is_object())
        for (const auto& [level, p] : probabilities.items()) Row(out, {"probability_" + level, JsonText(p)});
      const nlohmann::json& practice = Member(k, "practice");
      int n = 0;
      if (practice.is_array())
        for (const auto& p : practice)
          Row(out, {"practice_" + std::to_string(++n), JsonText(Member(p, "metric")) + ": " + JsonText(Member(p, "advice"))});
    }
  }
  out << '\n';
}

}  // namespace

std::string ReportCsv(const SessionReport& r) {
  std::ostringstream out;
  out << "[session]\n";
  Row(out, {"key", "value"});
  Row(out, {"id", std::to_string(r.session.id)});
  Row(out, {"kind", r.session.kind});
  Row(out, {"state", store::ToString(r.session.state)});
  Row(out, {"room", r.room ? r.room->name : ""});
  std::string ports;
  for (const auto& p : r.ports) ports += (ports.empty() ? "" : " ") + p.name;
  Row(out, {"ports", ports});
  Row(out, {r.session.task ? "task" : "procedure_type", r.subject()});
  Row(out, {"trainee", r.trainee ? r.trainee->name : ""});
  Row(out, {"created_at", r.session.created_at});
  Row(out, {"started_at", r.session.started_at.value_or("")});
  Row(out, {"stopped_at", r.session.stopped_at.value_or("")});
  Row(out, {"samples", std::to_string(r.samples.size())});
  Row(out, {"generated_at", r.generated_at});
  out << '\n';
  SamplesSection(out, r);
  MetricsSection(out, r);
  ScoreSection(out, r);
  out << "[phases]\n";
  Row(out, {"phase", "from_s", "to_s"});
  for (const auto& p : r.phases) Row(out, {p.name, Num(p.from_s), Num(p.to_s)});
  out << "\n[events]\n";
  Row(out, {"t_s", "port", "kind", "code", "detail"});
  for (const auto& e : r.events) Row(out, {Seconds(e.t_us), e.port, e.kind, e.code, e.detail_json});
  out << "\n[alerts]\n";
  Row(out, {"t_s", "port", "rule", "value", "detail"});
  for (const auto& a : r.alerts) Row(out, {Seconds(a.t_us), a.port, a.rule, Num(a.value), a.detail_json});
  return out.str();
}

std::vector<ToolRow> ReadReportCsvSamples(std::istream& in, const std::string& source) {
  // Lines outside [samples] become blank lines, which the tool CSV reader skips: its messages then name
  // the line of the whole file.
  std::ostringstream samples;
  std::string line;
  bool inside = false, found = false;
  while (std::getline(in, line)) {
    std::string bare = line;
    if (!bare.empty() && bare.back() == '\r') bare.pop_back();
    if (IsSectionLine(bare)) {
      inside = bare == "[samples]";
      found = found || inside;
      samples << '\n';
      continue;
    }
    samples << (inside ? bare : "") << '\n';
  }
  if (!found) throw std::invalid_argument(source + ": no [samples] section (not a smart-trocar CSV report)");
  std::istringstream text(samples.str());
  return ReadToolCsv(text, source);
}

}  // namespace st::server::report
