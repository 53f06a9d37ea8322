#include "server/analysis/basic_analyzer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace st::server::analysis {

namespace {

using analytics::InstrumentSample;

double Seconds(std::int64_t t_us) { return static_cast<double>(t_us) * 1e-6; }

// Per-port debounced occupancy, shared by the live and the final pass so that both agree on events.
class PortTracker {
 public:
  explicit PortTracker(int debounce) : debounce_(debounce) {}

  // Feeds one sample; returns the events it confirms (a code change held for `debounce` samples).
  std::vector<LiveEvent> add(const InstrumentSample& s) {
    std::vector<LiveEvent> out;
    if (s.code == current_) {
      pending_count_ = 0;
      return out;
    }
    if (s.code != pending_) {
      pending_ = s.code;
      pending_since_us_ = s.t_us;
      pending_count_ = 0;
    }
    if (++pending_count_ < debounce_) return out;
    // The change happened when it was first seen, not when it was confirmed.
    if (!current_.empty()) out.push_back({pending_since_us_, s.port, "remove", current_, nlohmann::json::object()});
    if (!pending_.empty()) out.push_back({pending_since_us_, s.port, "insert", pending_, nlohmann::json::object()});
    current_ = pending_;
    pending_count_ = 0;
    return out;
  }
  const std::string& current() const { return current_; }

 private:
  int debounce_;
  std::string current_, pending_;
  std::int64_t pending_since_us_ = 0;
  int pending_count_ = 0;
};

class BasicLive final : public LiveAnalysis {
 public:
  BasicLive(const SessionInfo& info, const BasicAnalyzerOptions& options) : info_(info), options_(options) {}

  LiveUpdate add(const std::vector<InstrumentSample>& samples) override {
    LiveUpdate update;
    for (const InstrumentSample& s : samples) {
      latest_us_ = std::max(latest_us_, s.t_us);
      auto& tracker = ports_.try_emplace(s.port, options_.debounce_samples).first->second;
      for (auto& e : tracker.add(s)) update.events.push_back(std::move(e));
      auto& last = last_tip_[s.port];
      if (s.has_tip() && s.present()) {
        if (last.valid && s.t_us > last.t_us) {
          const double speed = (s.tip_in_room_mm - last.tip).norm() / Seconds(s.t_us - last.t_us);
          if (speed > options_.max_tip_speed_mm_s)
            update.alerts.push_back({s.t_us, s.port, "tip_speed", speed, {{"limit_mm_s", options_.max_tip_speed_mm_s}}});
        }
        last = {true, s.t_us, s.tip_in_room_mm};
      } else {
        last.valid = false;
      }
    }
    const std::string phase = Phase();
    if (phase != phase_) {
      phase_ = phase;
      update.events.push_back({latest_us_, "", "phase", "", {{"phase", phase}}});
    }
    return update;
  }

  nlohmann::json status() const override {
    nlohmann::json ports = nlohmann::json::object();
    for (const auto& [port, tracker] : ports_) ports[port] = tracker.current();
    nlohmann::json predicted = nullptr;
    if (info_.expected_duration_s) predicted = std::max(*info_.expected_duration_s, Seconds(latest_us_));
    return {{"phase", phase_}, {"t_s", Seconds(latest_us_)}, {"predicted_end_s", predicted}, {"ports", ports},
            {"model", "basic_occupancy"}};
  }

 private:
  std::string Phase() const {
    for (const auto& [_, tracker] : ports_)
      if (!tracker.current().empty()) return "operating";
    return "idle";
  }
  struct LastTip {
    bool valid = false;
    std::int64_t t_us = 0;
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  };
  SessionInfo info_;
  BasicAnalyzerOptions options_;
  std::map<std::string, PortTracker> ports_;
  std::map<std::string, LastTip> last_tip_;
  std::int64_t latest_us_ = 0;
  std::string phase_ = "idle";
};

}  // namespace

std::string BasicAnalyzerOptions::Check() const {
  if (debounce_samples < 1) return "debounce_samples must be >= 1";
  if (!(max_tip_speed_mm_s > 0)) return "max_tip_speed_mm_s must be > 0";
  if (!(reference_time_s > 0) || !(reference_path_mm > 0)) return "reference_time_s and reference_path_mm must be > 0";
  return "";
}

BasicSessionAnalyzer::BasicSessionAnalyzer(BasicAnalyzerOptions options) : options_(options) {
  if (const auto why = options_.Check(); !why.empty()) throw std::invalid_argument("BasicAnalyzerOptions: " + why);
}

std::unique_ptr<LiveAnalysis> BasicSessionAnalyzer::start(const SessionInfo& session) const {
  return std::make_unique<BasicLive>(session, options_);
}

SessionAnalysis BasicSessionAnalyzer::finish(const SessionInfo& session,
                                             const std::vector<InstrumentSample>& samples) const {
  struct PortStats {
    explicit PortStats(int debounce) : tracker(debounce) {}
    PortTracker tracker;
    double occupied_s = 0, path_mm = 0, moving_s = 0;
    int insertions = 0;
    std::int64_t last_t_us = 0;
    std::optional<Eigen::Vector3d> last_tip;
    nlohmann::json intervals = nlohmann::json::array();
    std::optional<std::pair<std::string, double>> open;  // code, from_s
  };
  std::map<std::string, PortStats> ports;
  std::int64_t first_us = samples.empty() ? 0 : samples.front().t_us, last_us = first_us;
  nlohmann::json events = nlohmann::json::array();
  for (const InstrumentSample& s : samples) {
    last_us = std::max(last_us, s.t_us);
    auto& p = ports.try_emplace(s.port, options_.debounce_samples).first->second;
    for (const LiveEvent& e : p.tracker.add(s)) {
      events.push_back({{"t_s", Seconds(e.t_us)}, {"port", e.port}, {"kind", e.kind}, {"code", e.code}});
      if (e.kind == "remove" && p.open) {
        p.intervals.push_back({{"code", p.open->first}, {"from_s", p.open->second}, {"to_s", Seconds(e.t_us)}});
        p.open.reset();
      } else if (e.kind == "insert") {
        p.open = std::make_pair(e.code, Seconds(e.t_us));
        ++p.insertions;
      }
    }
    const bool occupied = !p.tracker.current().empty();
    if (occupied && p.last_t_us > 0) p.occupied_s += Seconds(s.t_us - p.last_t_us);
    if (occupied && s.has_tip()) {
      if (p.last_tip) {
        p.path_mm += (s.tip_in_room_mm - *p.last_tip).norm();
        p.moving_s += Seconds(s.t_us - p.last_t_us);
      }
      p.last_tip = s.tip_in_room_mm;
    } else {
      p.last_tip.reset();
    }
    p.last_t_us = s.t_us;
  }
  SessionAnalysis out;
  const double duration_s = Seconds(last_us - first_us);
  double total_path = 0;
  nlohmann::json per_port = nlohmann::json::object();
  nlohmann::json lanes = nlohmann::json::object();
  for (auto& [name, p] : ports) {
    if (p.open) p.intervals.push_back({{"code", p.open->first}, {"from_s", p.open->second}, {"to_s", Seconds(last_us)}});
    total_path += p.path_mm;
    per_port[name] = {{"occupied_s", p.occupied_s},
                      {"insertions", p.insertions},
                      {"path_length_mm", p.path_mm},
                      {"mean_speed_mm_s", p.moving_s > 0 ? p.path_mm / p.moving_s : 0.0}};
    lanes[name] = p.intervals;
  }
  out.metrics = {{"duration_s", duration_s}, {"samples", samples.size()}, {"path_length_mm", total_path},
                 {"ports", per_port}, {"model", "basic_path"}};
  if (samples.empty()) {
    out.score = {{"score", nullptr}, {"method", "basic_time_path"}, {"reason", "no samples"}};
  } else {
    const double time_part = std::min(1.0, options_.reference_time_s / std::max(duration_s, 1e-3));
    const double path_part = std::min(1.0, options_.reference_path_mm / std::max(total_path, 1e-3));
    out.score = {{"score", 50.0 * time_part + 50.0 * path_part},
                 {"method", "basic_time_path"},
                 {"components", {{"time", time_part}, {"path", path_part}}},
                 {"reference", {{"time_s", options_.reference_time_s}, {"path_mm", options_.reference_path_mm}}}};
  }
  nlohmann::json predicted = nullptr;
  if (session.expected_duration_s) predicted = *session.expected_duration_s;
  out.timeline = {{"duration_s", duration_s}, {"ports", lanes}, {"events", events},
                  {"expected_duration_s", predicted}, {"model", "basic_occupancy"}};
  return out;
}


}  // namespace st::server::analysis
