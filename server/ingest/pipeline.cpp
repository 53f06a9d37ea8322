#include "server/ingest/pipeline.h"

#include <algorithm>

namespace st::server::ingest {

using store::BatchOutcome;

IngestPipeline::IngestPipeline(store::Store& store, const analysis::SessionAnalyzer& analyzer, api::EventHub& hub,
                               api::Metrics& metrics)
    : store_(store), analyzer_(analyzer), hub_(hub), metrics_(metrics) {
  store::SessionFilter running;
  running.state = store::SessionState::kRunning;
  running.limit = 1000;
  for (;;) {
    const auto page = store_.list_sessions(running);
    for (const auto& s : page) start_live(s, /*replay=*/true);
    if (page.size() < static_cast<std::size_t>(running.limit)) break;
    running.after_id = page.back().id;
  }
}

analysis::SessionInfo IngestPipeline::info_of(const store::Session& s) {
  analysis::SessionInfo info;
  info.id = s.id;
  info.kind = s.kind;
  info.task = s.task.value_or("");
  for (const auto& i : store_.list_instruments()) info.instruments[i.code] = {i.name, i.type};
  if (s.procedure_type_id) {
    if (const auto type = store_.get_procedure_type(*s.procedure_type_id)) {
      info.procedure_type = type->name;
      info.expected_duration_s = type->expected_duration_s;
    }
  }
  return info;
}

std::shared_ptr<IngestPipeline::Live> IngestPipeline::start_live(const store::Session& session, bool replay) {
  auto live = std::make_shared<Live>();
  live->room_id = session.room_id;
  live->analysis = analyzer_.start(info_of(session));
  if (replay) {
    // Events of the replayed part were stored by the previous process; only the state is rebuilt here.
    auto samples = store_.read_samples(session.id);
    std::stable_sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.port < b.port; });
    std::size_t i = 0;
    while (i < samples.size()) {
      std::size_t j = i;
      while (j < samples.size() && samples[j].port == samples[i].port) ++j;
      live->analysis->add({samples.begin() + static_cast<long>(i), samples.begin() + static_cast<long>(j)});
      i = j;
    }
    live->alerts = store_.list_alerts(session.id).size();
  }
  std::lock_guard lock(mutex_);
  return live_.try_emplace(session.id, live).first->second;
}

std::shared_ptr<IngestPipeline::Live> IngestPipeline::live_of(store::Id session_id) {
  {
    std::lock_guard lock(mutex_);
    auto it = live_.find(session_id);
    if (it != live_.end()) return it->second;
  }
  return nullptr;
}

void IngestPipeline::publish(store::Id room_id, store::Id session_id, const std::string& event,
                             const nlohmann::json& data) {
  nlohmann::json msg = data;
  msg["room"] = room_id;
  msg["session"] = session_id;
  const std::string line = msg.dump();
  hub_.publish("room/" + std::to_string(room_id), event, line);
  hub_.publish("board", event, line);
}

BatchOutcome IngestPipeline::ingest(const store::IngestBatch& batch) {
  const BatchOutcome outcome = store_.commit_batch(batch);
  if (outcome == BatchOutcome::kDuplicate || outcome == BatchOutcome::kConflict) metrics_.ingest_duplicates++;
  if (outcome != BatchOutcome::kCommitted) return outcome;
  metrics_.ingest_batches++;
  metrics_.ingest_samples += batch.samples.size();
  metrics_.ingest_poses += batch.poses.size();
  auto live = live_of(batch.session_id);
  if (!live) return outcome;  // stopped meanwhile: the final analysis reads the stored samples
  std::vector<analytics::InstrumentSample> samples = batch.samples;
  std::stable_sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.t_us < b.t_us; });
  analysis::LiveUpdate update;
  nlohmann::json status;
  {
    std::lock_guard lock(live->mutex);
    update = live->analysis->add(samples);
    live->alerts += update.alerts.size();
    // A new prediction is news for the board even when no event came with it.
    nlohmann::json now = live->analysis->status();
    const auto p = now.find("prediction");
    const bool predicted = p != now.end() && !p->is_null() && (live->predictions.empty() || *p != live->predictions.back());
    if (predicted) live->predictions.push_back(*p);
    if (!update.empty() || predicted) status = std::move(now);
  }
  if (!update.empty()) {
    std::vector<store::Event> events;
    for (const auto& e : update.events)
      events.push_back({0, batch.session_id, e.t_us, e.port, e.kind, e.code, e.detail.dump()});
    std::vector<store::Alert> alerts;
    for (const auto& a : update.alerts)
      alerts.push_back({0, batch.session_id, a.t_us, a.port, a.rule, a.value, a.detail.dump()});
    if (!events.empty()) store_.add_events(events);
    if (!alerts.empty()) store_.add_alerts(alerts);
    for (const auto& e : update.events)
      publish(live->room_id, batch.session_id, "event",
              {{"t_s", e.t_us * 1e-6}, {"port", e.port}, {"kind", e.kind}, {"code", e.code}, {"detail", e.detail}});
    for (const auto& a : update.alerts)
      publish(live->room_id, batch.session_id, "alert",
              {{"t_s", a.t_us * 1e-6}, {"port", a.port}, {"rule", a.rule}, {"value", a.value}, {"detail", a.detail}});
  }
  if (!status.is_null()) publish(live->room_id, batch.session_id, "status", status);
  return outcome;
}

void IngestPipeline::on_started(const store::Session& session) {
  start_live(session, /*replay=*/false);
  publish(session.room_id, session.id, "session", {{"state", "running"}});
}

analysis::SessionAnalysis IngestPipeline::on_stopped(const store::Session& session) {
  {
    std::lock_guard lock(mutex_);
    live_.erase(session.id);
  }
  const auto samples = store_.read_samples(session.id);
  analysis::SessionAnalysis result = analyzer_.finish(info_of(session), samples);
  store::SessionResult row;
  row.metrics_json = result.metrics.dump();
  row.score_json = result.score.dump();
  row.timeline_json = result.timeline.dump();
  if (result.score.contains("score") && result.score["score"].is_number()) row.score = result.score["score"].get<double>();
  store_.put_result(session.id, row);
  publish(session.room_id, session.id, "session", {{"state", "stopped"}});
  return result;
}

nlohmann::json IngestPipeline::live_status(store::Id session_id) {
  auto live = live_of(session_id);
  if (!live) return nullptr;
  std::lock_guard lock(live->mutex);
  auto s = live->analysis->status();
  s["alerts"] = live->alerts;
  s["predictions"] = live->predictions;
  return s;
}

nlohmann::json IngestPipeline::board() {
  std::map<store::Id, std::pair<store::Id, std::shared_ptr<Live>>> by_room;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, live] : live_) by_room[live->room_id] = {id, live};
  }
  nlohmann::json rooms = nlohmann::json::array();
  for (const auto& room : store_.list_rooms()) {
    nlohmann::json r = {{"id", room.id}, {"name", room.name}, {"session", nullptr}, {"status", nullptr}};
    auto it = by_room.find(room.id);
    if (it != by_room.end()) {
      r["session"] = it->second.first;
      std::lock_guard lock(it->second.second->mutex);
      r["status"] = it->second.second->analysis->status();
      r["status"]["alerts"] = it->second.second->alerts;
    }
    rooms.push_back(std::move(r));
  }
  return {{"rooms", rooms}, {"at", store::NowIso8601()}};
}

}  // namespace st::server::ingest
