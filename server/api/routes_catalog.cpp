// Rooms, ports, the instrument catalog, procedure types and trainees.
#include "server/api/json_fields.h"
#include "server/api/json_views.h"
#include "server/api/routes.h"
#include "server/ingest/batch_parser.h"

namespace st::server::api {

namespace {

using auth::Role;
using auth::Roles;

const Roles kCatalogReaders{Role::kAdmin, Role::kCoordinator, Role::kInstructor, Role::kTrainee};
const Roles kAdmin{Role::kAdmin};
const Roles kTraining{Role::kAdmin, Role::kInstructor};
const Roles kTrainingAndSelf{Role::kAdmin, Role::kInstructor, Role::kTrainee};

const char* const kInstrumentTypes[] = {"grasper",      "scissors",  "hook",    "clip_applier", "needle_holder", "irrigator",
                                        "bipolar",      "specimen_bag", "retractor", "laparoscope", "other"};

store::Room RoomOr404(store::Store& store, store::Id id) {
  auto room = store.get_room(id);
  if (!room) throw ApiError(ErrorCode::kNotFound, "id", "room " + std::to_string(id));
  return *room;
}

}  // namespace

void AddCatalogRoutes(std::vector<Route>& routes, ServiceContext& ctx) {
  store::Store& store = ctx.store;

  routes.push_back({"GET", "/api/v1/rooms", kCatalogReaders, [&store](Call& c) {
                      nlohmann::json rooms = nlohmann::json::array();
                      for (const auto& r : store.list_rooms()) rooms.push_back(ToJson(r));
                      c.reply(200, {{"rooms", rooms}});
                    }});
  routes.push_back({"POST", "/api/v1/rooms", kAdmin, [&store](Call& c) {
                      const auto body = c.body();
                      const Fields f(body, "", {"name"});
                      const auto id = store.create_room(f.string("name", 100));
                      c.audit_target = "room/" + std::to_string(id);
                      c.reply(201, ToJson(*store.get_room(id)));
                    }});
  routes.push_back({"GET", "/api/v1/rooms/{id}", kCatalogReaders,
                    [&store](Call& c) { c.reply(200, ToJson(RoomOr404(store, c.id()))); }});
  routes.push_back({"GET", "/api/v1/rooms/{id}/ports", kCatalogReaders, [&store](Call& c) {
                      RoomOr404(store, c.id());
                      nlohmann::json ports = nlohmann::json::array();
                      for (const auto& p : store.list_ports(c.id())) ports.push_back(ToJson(p));
                      c.reply(200, {{"ports", ports}});
                    }});
  routes.push_back({"POST", "/api/v1/rooms/{id}/ports", kAdmin, [&store](Call& c) {
                      RoomOr404(store, c.id());
                      const auto body = c.body();
                      const Fields f(body, "", {"name", "rig"});
                      const std::string name = f.string("name", 16);
                      const std::string rig = f.has("rig") ? f.object("rig").dump() : "{}";
                      const auto id = store.create_port(c.id(), name, rig);
                      c.audit_target = "port/" + std::to_string(id);
                      c.reply(201, {{"id", id}, {"room", c.id()}, {"name", name}, {"rig", ParseStored(rig)}});
                    }});

  routes.push_back({"GET", "/api/v1/instruments", kCatalogReaders, [&store](Call& c) {
                      nlohmann::json list = nlohmann::json::array();
                      for (const auto& i : store.list_instruments()) list.push_back(ToJson(i));
                      c.reply(200, {{"instruments", list}});
                    }});
  routes.push_back({"POST", "/api/v1/instruments", kAdmin, [&store](Call& c) {
                      const auto body = c.body();
                      const Fields f(body, "",
                                     {"code", "name", "type", "marker_radius_mm", "marker_to_tip_mm", "shaft_diameter_mm"});
                      store::Instrument i;
                      if (!body.contains("code") || !body["code"].is_array() || body["code"].size() != 2 ||
                          !body["code"][0].is_string() || !body["code"][1].is_string())
                        throw ApiError(ErrorCode::kBadField, "/code", "expected two palette colour names");
                      i.code = body["code"][0].get<std::string>() + "+" + body["code"][1].get<std::string>();
                      if (!ingest::IsValidInstrumentCode(i.code))
                        throw ApiError(ErrorCode::kBadField, "/code", "unknown colour or half 0 not the lower index");
                      i.name = f.string("name", 100);
                      i.type = f.string("type", 32);
                      if (std::find(std::begin(kInstrumentTypes), std::end(kInstrumentTypes), i.type) ==
                          std::end(kInstrumentTypes))
                        throw ApiError(ErrorCode::kBadField, "/type", "not an instrument type of DESIGN.md");
                      i.marker_radius_mm = f.number("marker_radius_mm", 1, 100);
                      i.marker_to_tip_mm = f.number("marker_to_tip_mm", 10, 1000);
                      i.shaft_diameter_mm = f.number("shaft_diameter_mm", 1, 30);
                      i.id = store.upsert_instrument(i);
                      c.audit_target = "instrument/" + std::to_string(i.id);
                      c.reply(201, ToJson(i));
                    }});

  routes.push_back({"GET", "/api/v1/procedure-types", kCatalogReaders, [&store](Call& c) {
                      nlohmann::json list = nlohmann::json::array();
                      for (const auto& t : store.list_procedure_types()) list.push_back(ToJson(t));
                      c.reply(200, {{"procedure_types", list}});
                    }});
  routes.push_back({"POST", "/api/v1/procedure-types", kAdmin, [&store](Call& c) {
                      const auto body = c.body();
                      const Fields f(body, "", {"name", "expected_duration_s"});
                      store::ProcedureType t{0, f.string("name", 100), f.number("expected_duration_s", 1, 86400)};
                      t.id = store.create_procedure_type(t.name, t.expected_duration_s);
                      c.audit_target = "procedure-type/" + std::to_string(t.id);
                      c.reply(201, ToJson(t));
                    }});

  routes.push_back({"GET", "/api/v1/trainees", kTraining, [&store](Call& c) {
                      nlohmann::json list = nlohmann::json::array();
                      for (const auto& t : store.list_trainees()) list.push_back(ToJson(t));
                      c.reply(200, {{"trainees", list}});
                    }});
  routes.push_back({"POST", "/api/v1/trainees", kTraining, [&store](Call& c) {
                      const auto body = c.body();
                      const Fields f(body, "", {"name", "level"});
                      const std::string name = f.string("name", 100);
                      const std::string level = f.optional_string("level", 20).value_or("novice");
                      if (level != "novice" && level != "intermediate" && level != "expert")
                        throw ApiError(ErrorCode::kBadField, "/level", "novice, intermediate or expert");
                      const auto id = store.create_trainee(name, level);
                      c.audit_target = "trainee/" + std::to_string(id);
                      c.reply(201, ToJson(*store.get_trainee(id)));
                    }});
  routes.push_back({"GET", "/api/v1/trainees/{id}", kTrainingAndSelf, [&store](Call& c) {
                      c.require_own(c.id());
                      const auto t = store.get_trainee(c.id());
                      if (!t) throw ApiError(ErrorCode::kNotFound, "id", "trainee " + std::to_string(c.id()));
                      c.reply(200, ToJson(*t));
                    }});
  routes.push_back({"GET", "/api/v1/trainees/{id}/progress", kTrainingAndSelf, [&store](Call& c) {
                      c.require_own(c.id());
                      if (!store.get_trainee(c.id()))
                        throw ApiError(ErrorCode::kNotFound, "id", "trainee " + std::to_string(c.id()));
                      store::SessionFilter filter;
                      filter.trainee_id = c.id();
                      filter.state = store::SessionState::kStopped;
                      filter.limit = 1000;
                      nlohmann::json sessions = nlohmann::json::array();
                      for (;;) {
                        const auto page = store.list_sessions(filter);
                        for (const auto& s : page) {
                          const auto result = store.get_result(s.id);
                          sessions.push_back({{"session", s.id},
                                              {"task", s.task ? nlohmann::json(*s.task) : nlohmann::json(nullptr)},
                                              {"stopped_at", s.stopped_at.value_or("")},
                                              {"score", result && result->score ? nlohmann::json(*result->score)
                                                                                : nlohmann::json(nullptr)}});
                        }
                        if (page.size() < 1000) break;
                        filter.after_id = page.back().id;
                      }
                      c.reply(200, {{"trainee", c.id()}, {"sessions", sessions}});
                    }});
}

}  // namespace st::server::api
