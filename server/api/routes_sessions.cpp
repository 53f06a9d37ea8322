// Sessions: create, start, stop, list; the edge devices' batch ingest; results (metrics, score,
// trajectory, events, timeline) and the report route.
#include <algorithm>
#include <cmath>
#include <map>

#include "server/api/json_fields.h"
#include "server/api/json_views.h"
#include "server/api/result_cache.h"
#include "server/api/routes.h"
#include "server/ingest/batch_parser.h"
#include "server/report/report_format.h"

namespace st::server::api {

namespace {

using auth::Role;
using auth::Roles;

const Roles kOrganisers{Role::kAdmin, Role::kCoordinator, Role::kInstructor};
const Roles kViewers{Role::kAdmin, Role::kCoordinator, Role::kInstructor, Role::kTrainee};
const Roles kIngest{Role::kAdmin, Role::kDevice};

std::optional<store::SessionState> ParseState(const std::string& s) {
  if (s == "created") return store::SessionState::kCreated;
  if (s == "running") return store::SessionState::kRunning;
  if (s == "stopped") return store::SessionState::kStopped;
  return std::nullopt;
}

// The session of the path, visible to the caller, or the catalogue's 404/403.
store::Session Visible(Call& c, store::Store& store) {
  auto s = store.get_session(c.id());
  if (!s) throw ApiError(ErrorCode::kNotFound, "id", "session " + std::to_string(c.id()));
  c.require_own(s->trainee_id);
  return *s;
}

store::SessionResult StoredResult(const store::Session& s, store::Store& store) {
  if (s.state != store::SessionState::kStopped)
    throw ApiError(ErrorCode::kNotReady, "", "session " + std::to_string(s.id) + " is " + store::ToString(s.state));
  auto r = store.get_result(s.id);
  if (!r) throw ApiError(ErrorCode::kNotReady, "", "no stored result for session " + std::to_string(s.id));
  return *r;
}

// The stopped session's cached result bodies, or kNotFound / kNotReady / kForbidden.
std::shared_ptr<const CachedResult> Cached(Call& c, store::Store& store, ResultCache& cache) {
  auto cached = cache.get(c.id(), [&]() -> std::optional<CachedResult> {
    const auto s = store.get_session(c.id());
    if (!s || s->state != store::SessionState::kStopped) return std::nullopt;
    const auto r = store.get_result(s->id);
    if (!r) return std::nullopt;
    CachedResult out;
    out.trainee_id = s->trainee_id;
    out.metrics_body = nlohmann::json{{"session", s->id}, {"metrics", ParseStored(r->metrics_json)},
                                      {"computed_at", r->computed_at}}.dump();
    out.score_body = nlohmann::json{{"session", s->id},
                                    {"score", r->score ? nlohmann::json(*r->score) : nlohmann::json(nullptr)},
                                    {"detail", ParseStored(r->score_json)},
                                    {"computed_at", r->computed_at}}.dump();
    out.timeline_body = nlohmann::json{{"session", s->id}, {"live", false}, {"timeline", ParseStored(r->timeline_json)},
                                       {"status", nullptr}}.dump();
    return out;
  });
  if (!cached) {
    StoredResult(Visible(c, store), store);  // throws the right error
    throw ApiError(ErrorCode::kNotReady);
  }
  c.require_own(cached->trainee_id);
  return cached;
}

void ReplyText(Call& c, const std::string& body) {
  c.res.status = 200;
  c.res.set_content(body, "application/json");
}

nlohmann::json EventsJson(store::Store& store, store::Id id) {
  nlohmann::json events = nlohmann::json::array(), alerts = nlohmann::json::array();
  for (const auto& e : store.list_events(id)) events.push_back(ToJson(e));
  for (const auto& a : store.list_alerts(id)) alerts.push_back(ToJson(a));
  return {{"session", id}, {"events", events}, {"alerts", alerts}};
}

nlohmann::json TimelineJson(const store::Session& s, ServiceContext& ctx) {
  if (s.state == store::SessionState::kStopped) {
    const auto r = StoredResult(s, ctx.store);
    return {{"session", s.id}, {"live", false}, {"timeline", ParseStored(r.timeline_json)}, {"status", nullptr}};
  }
  // While running, the timeline is what the live analysis has found so far.
  auto events = EventsJson(ctx.store, s.id);
  return {{"session", s.id},
          {"live", true},
          {"timeline", {{"events", events["events"]}, {"alerts", events["alerts"]}}},
          {"status", ctx.pipeline.live_status(s.id)}};
}

std::string Target(store::Id session, const std::string& port, std::int64_t seq) {
  return "session/" + std::to_string(session) + "/" + port + "/" + std::to_string(seq);
}

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

void AddSessionRoutes(std::vector<Route>& routes, ServiceContext& ctx) {
  store::Store& store = ctx.store;
  ingest::IngestPipeline& pipeline = ctx.pipeline;
  auto cache = std::make_shared<ResultCache>();

  routes.push_back({"POST", "/api/v1/sessions", kOrganisers, [&store](Call& c) {
                      const auto body = c.body();
                      const Fields f(body, "", {"kind", "room", "procedure_type", "task", "trainee"});
                      store::Session s;
                      s.kind = f.string("kind", 20);
                      if (s.kind != "procedure" && s.kind != "training")
                        throw ApiError(ErrorCode::kBadField, "/kind", "\"procedure\" or \"training\"");
                      s.room_id = f.integer("room", 1, INT64_MAX);
                      if (!store.get_room(s.room_id))
                        throw ApiError(ErrorCode::kUnknownReference, "/room", "room " + std::to_string(s.room_id));
                      if (s.kind == "procedure") {
                        s.procedure_type_id = f.integer("procedure_type", 1, INT64_MAX);
                        if (!store.get_procedure_type(*s.procedure_type_id))
                          throw ApiError(ErrorCode::kUnknownReference, "/procedure_type");
                        if (f.has("task")) throw ApiError(ErrorCode::kBadField, "/task", "procedures take procedure_type");
                      } else {
                        s.task = f.string("task", 100);
                        if (f.has("procedure_type"))
                          throw ApiError(ErrorCode::kBadField, "/procedure_type", "training sessions take task");
                      }
                      s.trainee_id = f.optional_integer("trainee", 1, INT64_MAX);
                      if (s.trainee_id && !store.get_trainee(*s.trainee_id))
                        throw ApiError(ErrorCode::kUnknownReference, "/trainee");
                      const auto id = store.create_session(s);
                      c.audit_target = "session/" + std::to_string(id);
                      c.reply(201, {{"id", id}});
                    }});
  routes.push_back({"GET", "/api/v1/sessions", kViewers, [&store](Call& c) {
                      store::SessionFilter filter;
                      filter.room_id = c.query_int("room", 1, INT64_MAX);
                      filter.trainee_id = c.query_int("trainee", 1, INT64_MAX);
                      filter.after_id = c.query_int("after", 0, INT64_MAX).value_or(0);
                      filter.limit = static_cast<int>(c.query_int("limit", 1, 1000).value_or(50));
                      if (const auto kind = c.query("kind")) {
                        if (*kind != "procedure" && *kind != "training")
                          throw ApiError(ErrorCode::kBadQuery, "kind", "procedure or training");
                        filter.kind = *kind;
                      }
                      if (const auto state = c.query("state")) {
                        filter.state = ParseState(*state);
                        if (!filter.state) throw ApiError(ErrorCode::kBadQuery, "state", "created, running or stopped");
                      }
                      if (c.who().role == Role::kTrainee) {
                        if (filter.trainee_id && filter.trainee_id != c.who().trainee_id)
                          throw ApiError(ErrorCode::kForbidden, "trainee", "a trainee sees only its own sessions");
                        filter.trainee_id = c.who().trainee_id;
                      }
                      const auto page = store.list_sessions(filter);
                      nlohmann::json list = nlohmann::json::array();
                      for (const auto& s : page) list.push_back(ToJson(s));
                      const bool more = page.size() == static_cast<std::size_t>(filter.limit);
                      c.reply(200, {{"sessions", list},
                                    {"next_after", more ? nlohmann::json(page.back().id) : nlohmann::json(nullptr)}});
                    }});
  routes.push_back({"GET", "/api/v1/sessions/{id}", kViewers,
                    [&store](Call& c) { c.reply(200, ToJson(Visible(c, store))); }});
  routes.push_back({"POST", "/api/v1/sessions/{id}/start", kOrganisers, [&store, &pipeline](Call& c) {
                      const auto s = Visible(c, store);
                      if (!store.transition_session(s.id, store::SessionState::kCreated, store::SessionState::kRunning))
                        throw ApiError(ErrorCode::kBadState, "", std::string("session is ") + store::ToString(s.state));
                      const auto now = *store.get_session(s.id);
                      pipeline.on_started(now);
                      c.audit_target = "session/" + std::to_string(s.id);
                      c.reply(200, ToJson(now));
                    }});
  routes.push_back({"POST", "/api/v1/sessions/{id}/stop", kOrganisers, [&store, &pipeline](Call& c) {
                      const auto s = Visible(c, store);
                      if (!store.transition_session(s.id, store::SessionState::kRunning, store::SessionState::kStopped))
                        throw ApiError(ErrorCode::kBadState, "", std::string("session is ") + store::ToString(s.state));
                      const auto now = *store.get_session(s.id);
                      pipeline.on_stopped(now);
                      c.audit_target = "session/" + std::to_string(s.id);
                      c.reply(200, ToJson(now));
                    }});
  routes.push_back({"POST", "/api/v1/sessions/{id}/samples", kIngest, [&store, &pipeline, &ctx](Call& c) {
                      if (ctx.shutting_down()) throw ApiError(ErrorCode::kUnavailable);
                      const auto body = c.body();
                      auto batch = ingest::ParseIngestBatch(body, c.req.body, c.id());
                      batch.audit = c.audit_entry(Target(c.id(), batch.port, batch.seq));
                      if (!store.get_session(c.id()))
                        throw ApiError(ErrorCode::kNotFound, "id", "session " + std::to_string(c.id()));
                      switch (pipeline.ingest(batch)) {
                        case store::BatchOutcome::kCommitted: break;
                        case store::BatchOutcome::kDuplicate:
                          throw ApiError(ErrorCode::kDuplicateBatch, "/seq", std::to_string(batch.seq));
                        case store::BatchOutcome::kConflict:
                          throw ApiError(ErrorCode::kSeqConflict, "/seq", std::to_string(batch.seq));
                        case store::BatchOutcome::kNotRunning:
                          throw ApiError(ErrorCode::kBadState, "", "the session is not running");
                      }
                      c.reply(200, {{"committed", true},
                                    {"port", batch.port},
                                    {"seq", batch.seq},
                                    {"poses", batch.poses.size()},
                                    {"samples", batch.samples.size()}});
                    },
                    /*self_audited=*/true});
  routes.push_back({"GET", "/api/v1/sessions/{id}/metrics", kViewers,
                    [&store, cache](Call& c) { ReplyText(c, Cached(c, store, *cache)->metrics_body); }});
  routes.push_back({"GET", "/api/v1/sessions/{id}/score", kViewers,
                    [&store, cache](Call& c) { ReplyText(c, Cached(c, store, *cache)->score_body); }});
  routes.push_back({"GET", "/api/v1/sessions/{id}/trajectory", kViewers, [&store](Call& c) {
                      const auto s = Visible(c, store);
                      const auto port = c.query("port");
                      const auto max_points = c.query_int("max_points", 2, 100000).value_or(2000);
                      std::vector<analytics::InstrumentSample> samples;
                      for (auto& x : store.read_samples(s.id))
                        if (!port || x.port == *port) samples.push_back(std::move(x));
                      // Uniform decimation per port, max_points shared among the ports: decimating the
                      // interleaved stream as one would keep only the ports whose samples fall on the
                      // stride. Each port keeps its first samples' time base; the answer is in time order.
                      const std::size_t n = samples.size();
                      std::map<std::string, std::vector<std::size_t>> by_port;
                      for (std::size_t i = 0; i < n; ++i) by_port[samples[i].port].push_back(i);
                      const std::size_t per_port =
                          std::max<std::size_t>(2, static_cast<std::size_t>(max_points) / std::max<std::size_t>(1, by_port.size()));
                      std::size_t stride = 1;
                      std::vector<std::size_t> kept;
                      for (const auto& [name, indices] : by_port) {
                        const std::size_t m = indices.size();
                        const std::size_t port_stride = m <= per_port ? 1 : (m + per_port - 1) / per_port;
                        stride = std::max(stride, port_stride);
                        for (std::size_t k = 0; k < m; k += port_stride) kept.push_back(indices[k]);
                      }
                      std::sort(kept.begin(), kept.end());
                      nlohmann::json points = nlohmann::json::array();
                      for (const std::size_t i : kept) {
                        const auto& x = samples[i];
                        points.push_back({{"t_s", x.t_us * 1e-6},
                                          {"port", x.port},
                                          {"instrument", x.code},
                                          {"insertion_mm", Finite(x.insertion_mm)},
                                          {"tip_mm", x.has_tip() ? nlohmann::json{x.tip_in_room_mm.x(), x.tip_in_room_mm.y(),
                                                                                   x.tip_in_room_mm.z()}
                                                                 : nlohmann::json(nullptr)}});
                      }
                      c.reply(200, {{"session", s.id}, {"total", n}, {"stride", stride}, {"points", points}});
                    }});
  routes.push_back({"GET", "/api/v1/sessions/{id}/events", kViewers,
                    [&store](Call& c) { c.reply(200, EventsJson(store, Visible(c, store).id)); }});
  routes.push_back({"GET", "/api/v1/sessions/{id}/timeline", kViewers, [&store, &ctx, cache](Call& c) {
                      if (const auto hit = cache->peek(c.id())) {  // stopped and read before: no store access
                        c.require_own(hit->trainee_id);
                        return ReplyText(c, hit->timeline_body);
                      }
                      const auto s = Visible(c, store);
                      if (s.state == store::SessionState::kStopped) ReplyText(c, Cached(c, store, *cache)->timeline_body);
                      else c.reply(200, TimelineJson(s, ctx));
                    }});
  routes.push_back({"GET", "/api/v1/sessions/{id}/report", kViewers, [&store, &ctx](Call& c) {
                      const auto s = Visible(c, store);  // 404, or 403 for another trainee's session
                      const std::string name = c.query("format").value_or("json");
                      const auto format = report::ParseFormat(name);
                      if (!format) throw ApiError(ErrorCode::kBadQuery, "format", "html, pdf, csv or json");
                      const auto gathered = report::GatherSessionReport(store, s.id, report::NeedsOf(*format));
                      if (!gathered) throw ApiError(ErrorCode::kNotFound, "id", "session " + std::to_string(s.id));
                      const nlohmann::json live =
                          s.state == store::SessionState::kStopped ? nlohmann::json(nullptr) : ctx.pipeline.live_status(s.id);
                      c.res.status = 200;
                      c.res.set_content(report::RenderReport(*gathered, *format, live), report::MediaType(*format));
                      // Files to keep are downloads; the JSON stays a plain API answer.
                      if (*format != report::Format::kJson)
                        c.res.set_header("Content-Disposition",
                                         "attachment; filename=\"" + report::FileName(*gathered, *format) + "\"");
                    }});
}

}  // namespace st::server::api
