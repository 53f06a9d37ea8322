#include "server/api/json_views.h"

namespace st::server::api {

namespace {
template <class T>
nlohmann::json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json ParseStored(const std::string& text) {
  auto v = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  return v.is_discarded() ? nlohmann::json::object() : v;
}

nlohmann::json ToJson(const store::Room& r) { return {{"id", r.id}, {"name", r.name}, {"created_at", r.created_at}}; }

nlohmann::json ToJson(const store::Port& p) {
  return {{"id", p.id}, {"room", p.room_id}, {"name", p.name}, {"rig", ParseStored(p.rig_json)}};
}

nlohmann::json ToJson(const store::Instrument& i) {
  return {{"id", i.id},
          {"code", i.code},
          {"name", i.name},
          {"type", i.type},
          {"marker_radius_mm", i.marker_radius_mm},
          {"marker_to_tip_mm", i.marker_to_tip_mm},
          {"shaft_diameter_mm", i.shaft_diameter_mm}};
}

nlohmann::json ToJson(const store::ProcedureType& t) {
  return {{"id", t.id}, {"name", t.name}, {"expected_duration_s", t.expected_duration_s}};
}

nlohmann::json ToJson(const store::Trainee& t) { return {{"id", t.id}, {"name", t.name}, {"level", t.level}}; }

nlohmann::json ToJson(const store::Session& s) {
  return {{"id", s.id},
          {"kind", s.kind},
          {"room", s.room_id},
          {"procedure_type", OrNull(s.procedure_type_id)},
          {"task", OrNull(s.task)},
          {"trainee", OrNull(s.trainee_id)},
          {"state", store::ToString(s.state)},
          {"created_at", s.created_at},
          {"started_at", OrNull(s.started_at)},
          {"stopped_at", OrNull(s.stopped_at)}};
}

nlohmann::json ToJson(const store::Event& e) {
  return {{"id", e.id}, {"t_s", e.t_us * 1e-6}, {"port", e.port}, {"kind", e.kind}, {"code", e.code},
          {"detail", ParseStored(e.detail_json)}};
}

nlohmann::json ToJson(const store::Alert& a) {
  return {{"id", a.id}, {"t_s", a.t_us * 1e-6}, {"port", a.port}, {"rule", a.rule}, {"value", NumberOrNull(a.value)},
          {"detail", ParseStored(a.detail_json)}};
}

nlohmann::json ToJson(const store::TokenRecord& t) {
  return {{"id", t.id}, {"role", t.role}, {"trainee", OrNull(t.trainee_id)}, {"label", t.label},
          {"created_at", t.created_at}, {"revoked_at", OrNull(t.revoked_at)}};
}

nlohmann::json ToJson(const store::AuditEntry& a) {
  return {{"id", a.id},         {"at", a.at},         {"token", OrNull(a.token_id)}, {"role", a.role},
          {"action", a.action}, {"target", a.target}, {"status", a.status}};
}

nlohmann::json ToJson(const store::Job& j) {
  return {{"id", j.id},
          {"kind", j.kind},
          {"state", j.state},
          {"progress", j.progress},
          {"session", OrNull(j.session_id)},
          {"detail", ParseStored(j.detail_json)},
          {"error", j.error},
          {"created_at", j.created_at},
          {"updated_at", j.updated_at}};
}

}  // namespace st::server::api
