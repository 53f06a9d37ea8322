#include "server/analysis/engine_analyzer.h"

#include <algorithm>

#include "analytics/metrics/session_metrics.h"
#include "analytics/timeline/procedure_monitor.h"
#include "server/io/metrics_json.h"
#include "server/io/procedure_model_io.h"

namespace st::server::analysis {

namespace {

using analytics::InstrumentSample;

// Samples with the catalog's name and type filled in, as the engine's event detector and phase
// signatures expect them.
InstrumentSample WithCatalog(InstrumentSample s, const SessionInfo& info) {
  if (s.code.empty()) return s;
  auto it = info.instruments.find(s.code);
  if (it != info.instruments.end()) {
    if (s.instrument.empty()) s.instrument = it->second.name;
    if (s.type.empty()) s.type = it->second.type;
  } else if (s.instrument.empty()) {
    s.instrument = s.code;  // as the timeline does for codes the catalog does not know
  }
  return s;
}

// The model's expected phase plan, for the room page's timeline: median and 10-90 % duration of each.
nlohmann::json PlanJson(const analytics::ProcedureModel& model) {
  nlohmann::json plan = nlohmann::json::array();
  for (const auto& p : model.phases)
    plan.push_back({{"phase", p.name}, {"median_s", p.duration.Median()}, {"p10_s", p.duration.Quantile(0.1)},
                    {"p90_s", p.duration.Quantile(0.9)}, {"presence", p.presence}});
  return plan;
}

void Collect(const analytics::MonitorUpdate& u, LiveUpdate* out, std::optional<analytics::Prediction>* prediction) {
  for (const auto& e : u.events)
    out->events.push_back({e.t_us, e.port, analytics::ToString(e.kind), e.instrument, server::EventToJson(e)});
  for (const auto& a : u.alerts)
    out->alerts.push_back({a.t_us, a.port, a.rule, a.value, server::AlertToJson(a)});
  if (u.prediction) *prediction = u.prediction;
}

class MonitorLive final : public LiveAnalysis {
 public:
  MonitorLive(const SessionInfo& info, const analytics::ProcedureModel& model, std::unique_ptr<LiveAnalysis> occupancy)
      : info_(info), monitor_(model), occupancy_(std::move(occupancy)) {}

  LiveUpdate add(const std::vector<InstrumentSample>& samples) override {
    // The occupancy analysis only keeps the ports' current instruments for the status here: events,
    // phases and alerts (its tip-speed rule included) come from the monitor, with its hysteresis.
    occupancy_->add(samples);
    LiveUpdate update;
    for (const auto& raw : samples) {
      const InstrumentSample s = WithCatalog(raw, info_);
      latest_us_ = std::max(latest_us_, s.t_us);
      Collect(monitor_.Push(s), &update, &prediction_);
    }
    const std::string phase = phase_name();
    if (phase != phase_) {
      phase_ = phase;
      update.events.push_back({latest_us_, "", "phase", "", {{"phase", phase}}});
    }
    return update;
  }

  nlohmann::json status() const override {
    nlohmann::json s = occupancy_->status();
    s["phase"] = phase_;
    s["t_s"] = latest_us_ * 1e-6;
    s["model"] = monitor_.model().name;
    s["in_procedure"] = monitor_.in_procedure();
    s["plan"] = PlanJson(monitor_.model());
    s["predicted_end_s"] = nullptr;
    if (prediction_) {
      s["prediction"] = server::PredictionToJson(*prediction_);
      s["predicted_end_s"] = prediction_->predicted_end_us * 1e-6;
    }
    return s;
  }

 private:
  std::string phase_name() const {
    if (!monitor_.in_procedure()) return "idle";
    const auto estimate = monitor_.phase();
    if (estimate.phase < 0 || estimate.phase >= static_cast<int>(monitor_.model().phases.size())) return "starting";
    return monitor_.model().phases[static_cast<std::size_t>(estimate.phase)].name;
  }
  SessionInfo info_;
  analytics::ProcedureMonitor monitor_;
  std::unique_ptr<LiveAnalysis> occupancy_;
  std::optional<analytics::Prediction> prediction_;
  std::int64_t latest_us_ = 0;
  std::string phase_ = "idle";
};

}  // namespace

EngineSessionAnalyzer::EngineSessionAnalyzer(EngineAnalyzerOptions options)
    : options_(std::move(options)),
      default_model_(options_.default_model ? *options_.default_model : server::DefaultCholecystectomyModel()),
      basic_(options_.basic) {
  if (const auto why = default_model_.Check(); !why.empty()) throw std::invalid_argument("procedure model: " + why);
}

const analytics::ProcedureModel& EngineSessionAnalyzer::model_for(const SessionInfo& session) const {
  auto it = options_.procedure_models.find(session.procedure_type);
  return it != options_.procedure_models.end() ? it->second : default_model_;
}

std::unique_ptr<LiveAnalysis> EngineSessionAnalyzer::start(const SessionInfo& session) const {
  if (session.kind != "procedure") return basic_.start(session);
  return std::make_unique<MonitorLive>(session, model_for(session), basic_.start(session));
}

SessionAnalysis EngineSessionAnalyzer::finish(const SessionInfo& session, const std::vector<InstrumentSample>& raw) const {
  SessionAnalysis out = basic_.finish(session, raw);
  std::vector<InstrumentSample> samples;
  samples.reserve(raw.size());
  for (const auto& s : raw) samples.push_back(WithCatalog(s, session));

  // Metrics: the engine's, with the occupancy figures kept beside them. A failure of the engine on odd
  // input is reported in the answer; the stop itself never fails for it.
  nlohmann::json metrics = out.metrics;
  std::optional<analytics::SessionMetrics> engine;
  try {
    engine = analytics::ComputeSessionMetrics(samples);
    metrics["engine"] = server::ToJson(*engine);
  } catch (const std::invalid_argument& e) {
    metrics["engine"] = nullptr;
    metrics["engine_error"] = e.what();
  }
  out.metrics = metrics;

  auto cohort = options_.cohorts.find(session.task);
  if (engine && cohort != options_.cohorts.end()) {
    const analytics::SkillScore skill = analytics::ScoreTrial(cohort->second, engine->summary);
    out.score = {{"score", 50.0 * skill.probabilities[1] + 100.0 * skill.probabilities[2]},
                 {"method", "cohort"},
                 {"cohort", cohort->second.task},
                 {"skill", server::ToJson(skill)}};
  } else {
    out.score["cohort"] = nullptr;
    out.score["note"] = session.kind == "training" ? "no cohort for task '" + session.task + "'; basic score"
                                                   : "procedures are not skill-scored; basic score";
  }

  if (session.kind == "procedure" && !samples.empty()) {
    std::stable_sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.t_us < b.t_us; });
    analytics::ProcedureMonitor monitor(model_for(session));
    LiveUpdate all;
    std::optional<analytics::Prediction> prediction;
    nlohmann::json predictions = nlohmann::json::array();
    auto take = [&](const analytics::MonitorUpdate& u) {
      Collect(u, &all, &prediction);
      if (u.prediction) predictions.push_back(server::PredictionToJson(*u.prediction));
    };
    for (const auto& s : samples) take(monitor.Push(s));
    take(monitor.Finish(samples.back().t_us));
    nlohmann::json events = nlohmann::json::array(), alerts = nlohmann::json::array();
    for (const auto& e : all.events) events.push_back(e.detail);
    for (const auto& a : all.alerts) alerts.push_back(a.detail);
    out.timeline["procedure"] = {{"model", monitor.model().name}, {"events", events}, {"alerts", alerts},
                                 {"predictions", predictions}, {"plan", PlanJson(monitor.model())}};
  }
  return out;
}

std::unique_ptr<SessionAnalyzer> MakeDefaultAnalyzer() { return std::make_unique<EngineSessionAnalyzer>(); }

}  // namespace st::server::analysis
