// The report formats by name, with the media type and file name each is served under, and the one call
// that renders a gathered report in any of them (used by the API route and `smart-trocar report`).
// Thread-safety: pure functions.
#pragma once
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "server/report/session_report.h"

namespace st::server::report {

enum class Format { kJson, kCsv, kHtml, kPdf };

// "json", "csv", "html" or "pdf"; nothing for anything else.
std::optional<Format> ParseFormat(const std::string& name);
const char* FormatName(Format f);
// "application/json", "text/csv; charset=utf-8", "text/html; charset=utf-8", "application/pdf".
const char* MediaType(Format f);
// "session-12-report.pdf"
std::string FileName(const SessionReport& report, Format f);

// What format f needs from the store.
GatherOptions NeedsOf(Format f);

// The report's bytes in format f; live_status as in ReportJson (only the JSON carries it).
std::string RenderReport(const SessionReport& report, Format f, const nlohmann::json& live_status = nullptr);

}  // namespace st::server::report
