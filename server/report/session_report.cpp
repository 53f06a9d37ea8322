#include "server/report/session_report.h"

#include <algorithm>

namespace st::server::report {

namespace {

nlohmann::json ParseOrNull(const std::string& text) {
  if (text.empty()) return nullptr;
  auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}

std::vector<PhaseSpan> Phases(const std::vector<store::Event>& events, double end_s) {
  std::vector<PhaseSpan> out;
  for (const auto& e : events) {
    if (e.kind != "phase") continue;
    const auto detail = ParseOrNull(e.detail_json);
    std::string name = detail.is_object() && detail.contains("phase") && detail["phase"].is_string()
                           ? detail["phase"].get<std::string>()
                           : e.code;
    const double t_s = static_cast<double>(e.t_us) * 1e-6;
    if (!out.empty()) out.back().to_s = t_s;
    out.push_back({std::move(name), t_s, std::max(t_s, end_s)});
  }
  return out;
}

}  // namespace

std::string SessionReport::subject() const {
  if (session.task) return *session.task;
  if (procedure_type) return procedure_type->name;
  return "";
}

std::string SessionReport::title() const {
  std::string t = session.kind + " session " + std::to_string(session.id);
  if (const auto s = subject(); !s.empty()) t += " \xC2\xB7 " + s;
  return t;
}

double SessionReport::duration_s() const {
  if (samples.empty()) return 0.0;
  return static_cast<double>(samples.back().t_us - samples.front().t_us) * 1e-6;
}

std::optional<SessionReport> GatherSessionReport(store::Store& store, store::Id session_id, GatherOptions options) {
  auto session = store.get_session(session_id);
  if (!session) return std::nullopt;
  SessionReport r;
  r.session = *session;
  r.generated_at = store::NowIso8601();
  r.room = store.get_room(session->room_id);
  if (r.room) r.ports = store.list_ports(r.room->id);
  if (session->procedure_type_id) r.procedure_type = store.get_procedure_type(*session->procedure_type_id);
  if (session->trainee_id) r.trainee = store.get_trainee(*session->trainee_id);
  for (auto& i : store.list_instruments()) r.instruments.emplace(i.code, i);
  if (options.samples) r.samples = store.read_samples(session_id);
  for (auto& s : r.samples) {
    if (s.code.empty()) continue;
    const auto it = r.instruments.find(s.code);
    if (it == r.instruments.end()) continue;
    if (s.instrument.empty()) s.instrument = it->second.name;
    if (s.type.empty()) s.type = it->second.type;
  }
  r.result = store.get_result(session_id);
  r.metrics = r.score = r.timeline = nullptr;
  if (r.result) {
    r.metrics = ParseOrNull(r.result->metrics_json);
    r.score = ParseOrNull(r.result->score_json);
    r.timeline = ParseOrNull(r.result->timeline_json);
  }
  r.events = store.list_events(session_id);
  r.alerts = store.list_alerts(session_id);
  const double end_s = r.samples.empty() ? 0.0 : static_cast<double>(r.samples.back().t_us) * 1e-6;
  r.phases = Phases(r.events, end_s);
  r.series = BuildReportSeries(r.samples);
  return r;
}

}  // namespace st::server::report
