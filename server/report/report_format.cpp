#include "server/report/report_format.h"

#include "server/report/report_csv.h"
#include "server/report/report_html.h"
#include "server/report/report_json.h"
#include "server/report/report_pdf.h"

namespace st::server::report {

std::optional<Format> ParseFormat(const std::string& name) {
  if (name == "json") return Format::kJson;
  if (name == "csv") return Format::kCsv;
  if (name == "html") return Format::kHtml;
  if (name == "pdf") return Format::kPdf;
  return std::nullopt;
}

const char* FormatName(Format f) {
  switch (f) {
    case Format::kJson: return "json";
    case Format::kCsv: return "csv";
    case Format::kHtml: return "html";
    case Format::kPdf: return "pdf";
  }
  return "json";
}

const char* MediaType(Format f) {
  switch (f) {
    case Format::kJson: return "application/json";
    case Format::kCsv: return "text/csv; charset=utf-8";
    case Format::kHtml: return "text/html; charset=utf-8";
    case Format::kPdf: return "application/pdf";
  }
  return "application/octet-stream";
}

std::string FileName(const SessionReport& report, Format f) {
  return "session-" + std::to_string(report.session.id) + "-report." + FormatName(f);
}

GatherOptions NeedsOf(Format f) {
  GatherOptions options;
  options.samples = f != Format::kJson;
  return options;
}

std::string RenderReport(const SessionReport& report, Format f, const nlohmann::json& live_status) {
  switch (f) {
    case Format::kJson: return ReportJson(report, live_status).dump();
    case Format::kCsv: return ReportCsv(report);
    case Format::kHtml: return ReportHtml(report);
    case Format::kPdf: return ReportPdf(report);
  }
  return "";
}

}  // namespace st::server::report
