// The coordinator's board, the Server-Sent-Event streams of a room and of the board, /healthz and the
// Prometheus /metrics.
#include "server/api/routes.h"

namespace st::server::api {

namespace {

using auth::Role;
using auth::Roles;

const Roles kBoardReaders{Role::kAdmin, Role::kCoordinator};
const Roles kRoomWatchers{Role::kAdmin, Role::kCoordinator, Role::kInstructor};

// Streams a subscription as text/event-stream: a snapshot first, then every message, with a comment
// line as keep-alive when nothing happened for a second (so dead clients are noticed).
void Stream(httplib::Response& res, std::shared_ptr<Subscription> sub, std::string snapshot) {
  auto first = std::make_shared<bool>(true);
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider("text/event-stream", [sub, first, snapshot](std::size_t, httplib::DataSink& sink) {
    if (*first) {
      *first = false;
      const std::string frame = ": connected\n\nevent: snapshot\ndata: " + snapshot + "\n\n";
      return sink.write(frame.data(), frame.size());
    }
    const auto msg = sub->next(std::chrono::milliseconds(1000));
    if (!msg && sub->closed()) {
      sink.done();
      return true;
    }
    const std::string frame = msg ? *msg : std::string(": keep-alive\n\n");
    return sink.write(frame.data(), frame.size());
  });
}

// The board with the flag that says whether its rooms are simulated.
nlohmann::json Board(ServiceContext& ctx) {
  nlohmann::json board = ctx.pipeline.board();
  board["demo"] = ctx.demo;
  return board;
}

}  // namespace

void AddLiveRoutes(std::vector<Route>& routes, ServiceContext& ctx) {
  routes.push_back({"GET", "/healthz", std::nullopt, [&ctx](Call& c) {
                      const bool down = ctx.shutting_down();
                      c.reply(down ? 503 : 200, {{"status", down ? "stopping" : "ok"}, {"demo", ctx.demo}});
                    }});
  routes.push_back({"GET", "/metrics", std::nullopt, [&ctx](Call& c) {
                      c.res.status = 200;
                      c.res.set_content(ctx.metrics.exposition(), "text/plain; version=0.0.4");
                    }});
  routes.push_back({"GET", "/api/v1/board", kBoardReaders, [&ctx](Call& c) { c.reply(200, Board(ctx)); }});
  routes.push_back({"GET", "/api/v1/board/events", kBoardReaders, [&ctx](Call& c) {
                      Stream(c.res, ctx.hub.subscribe("board"), Board(ctx).dump());
                    }});
  routes.push_back({"GET", "/api/v1/rooms/{id}/events", kRoomWatchers, [&ctx](Call& c) {
                      if (!ctx.store.get_room(c.id()))
                        throw ApiError(ErrorCode::kNotFound, "id", "room " + std::to_string(c.id()));
                      nlohmann::json snapshot = nullptr;
                      // Named: a range-for over board()["rooms"] would iterate a destroyed temporary.
                      const nlohmann::json board = ctx.pipeline.board();
                      for (const auto& room : board["rooms"])
                        if (room["id"] == c.id()) snapshot = room;
                      Stream(c.res, ctx.hub.subscribe("room/" + std::to_string(c.id())), snapshot.dump());
                    }});
}

}  // namespace st::server::api
