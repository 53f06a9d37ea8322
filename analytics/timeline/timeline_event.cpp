#include "analytics/timeline/timeline_event.h"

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

}  // namespace st::analytics
