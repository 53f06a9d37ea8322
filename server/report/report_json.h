// The JSON report: what GET /api/v1/sessions/{id}/report?format=json has always answered
// (schema/openapi.yaml): {"session", "events": {"session", "events", "alerts"}, "timeline": {"session",
// "live", "timeline", "status"}, "metrics", "score"}, metrics and score the stored documents or null.
// Thread-safety: pure function.
#pragma once
#include <nlohmann/json.hpp>

#include "server/report/session_report.h"

namespace st::server::report {

// live_status: the live analysis' status of a session that has not stopped (null when there is none or
// the report is read straight from the store, as `smart-trocar report` does).
nlohmann::json ReportJson(const SessionReport& report, const nlohmann::json& live_status = nullptr);

}  // namespace st::server::report
