// The HTML report: one self-contained printable page (A4 print CSS in its own <style>, plots as SVG
// images in data: URIs drawn by the same Cairo code as the PDF, no script, no outside resource), with
// the same sections as the PDF. It is served as a download (Content-Disposition: attachment), so the
// API's Content-Security-Policy does not apply to it once saved and opened.
// Thread-safety: pure function.
#pragma once
#include <string>

#include "server/report/session_report.h"

namespace st::server::report {

std::string ReportHtml(const SessionReport& report);

// Text with &, <, >, " and ' escaped for HTML content and attribute values.
std::string HtmlEscape(const std::string& text);

}  // namespace st::server::report
