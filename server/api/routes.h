// The routes of the HTTP API (DESIGN.md, "HTTP API"; schema/openapi.yaml describes each). Grouped by
// file: routes_catalog.cpp (rooms, ports, instruments, procedure types, trainees), routes_sessions.cpp
// (sessions, ingest, results), routes_live.cpp (board, event streams, health, metrics), routes_admin.cpp
// (tokens, audit, jobs).
// Thread-safety: handlers are called concurrently; everything they share is thread-safe.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "server/api/event_hub.h"
#include "server/api/router.h"
#include "server/ingest/pipeline.h"

namespace st::server::ingest {
class JobRunner;
}

namespace st::server::api {

struct ServiceContext {
  store::Store& store;
  ingest::IngestPipeline& pipeline;
  auth::TokenAuthenticator& auth;
  EventHub& hub;
  Metrics& metrics;
  ingest::JobRunner* jobs = nullptr;  // nothing: POST /jobs answers that uploads are not configured
  std::function<bool()> shutting_down = [] { return false; };
  bool demo = false;  // the data are simulated (ServiceConfig::demo)
};

void AddCatalogRoutes(std::vector<Route>& routes, ServiceContext& ctx);
void AddSessionRoutes(std::vector<Route>& routes, ServiceContext& ctx);
void AddLiveRoutes(std::vector<Route>& routes, ServiceContext& ctx);
void AddAdminRoutes(std::vector<Route>& routes, ServiceContext& ctx);

// All of the above.
std::vector<Route> ApiRoutes(ServiceContext& ctx);

}  // namespace st::server::api
