#include "analytics/timeline/timeline_event.h"

#include <cstdio>

namespace st::analytics {

const char* ToString(EventKind kind) {
  switch (kind) {
    case EventKind::kInsertion: return "insertion";
    case EventKind::kRemoval: return "removal";
    case EventKind::kExchange: return "exchange";
    case EventKind::kPortIdle: return "port_idle";
    case EventKind::kProcedureStart: return "procedure_start";
    case EventKind::kProcedureEnd: return "procedure_end";
  }
  return "unknown";
}

std::string AlertText(const char* fmt, const std::string& a, double x) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a.c_str(), x);
  return buf;
}

}  // namespace st::analytics
