#include "server/report/report_json.h"

#include "server/api/json_views.h"

namespace st::server::report {

nlohmann::json ReportJson(const SessionReport& r, const nlohmann::json& live_status) {
  nlohmann::json events = nlohmann::json::array(), alerts = nlohmann::json::array();
  for (const auto& e : r.events) events.push_back(api::ToJson(e));
  for (const auto& a : r.alerts) alerts.push_back(api::ToJson(a));
  const bool stopped = r.session.state == store::SessionState::kStopped;
  nlohmann::json timeline;
  if (stopped) {
    timeline = {{"session", r.session.id},
                {"live", false},
                {"timeline", r.timeline.is_object() ? r.timeline : nlohmann::json::object()},
                {"status", nullptr}};
  } else {
    // Before the stop the timeline is what the live analysis has found so far.
    timeline = {{"session", r.session.id},
                {"live", true},
                {"timeline", {{"events", events}, {"alerts", alerts}}},
                {"status", live_status}};
  }
  return {{"session", api::ToJson(r.session)},
          {"events", {{"session", r.session.id}, {"events", events}, {"alerts", alerts}}},
          {"timeline", timeline},
          {"metrics", r.metrics.is_object() ? r.metrics : nlohmann::json(nullptr)},
          {"score", r.score.is_object() ? r.score : nlohmann::json(nullptr)}};
}

}  // namespace st::server::report
