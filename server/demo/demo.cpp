#include "server/demo/demo.h"

#include <httplib.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <iostream>
#include <random>
#include <set>
#include <stdexcept>

#include "analytics/timeline/cholecystectomy_simulator.h"
#include "server/auth/tokens.h"
#include "server/demo/demo_cohort.h"
#include "server/demo/trainee_motion.h"
#include "server/io/procedure_model_io.h"

namespace st::server::demo {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr std::int64_t kSecond = 1000000;

std::int64_t Us(double s) { return static_cast<std::int64_t>(s * 1e6); }

// Process CPU time, seconds (every thread: rendering, tracking, HTTP, store, analysis).
double ProcessCpuS() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

enum class Anomaly { kNone, kLongPhase, kFailingClipApplier, kIdleRetractor };

const char* ToString(Anomaly a) {
  switch (a) {
    case Anomaly::kLongPhase: return "long_phase";
    case Anomaly::kFailingClipApplier: return "failing_clip_applier";
    case Anomaly::kIdleRetractor: return "idle_retractor";
    default: return "none";
  }
}

// Every fourth procedure of a room is normal; the others carry one anomaly, staggered across rooms so
// that the first round already shows each kind.
Anomaly AnomalyOf(int room, int procedure, bool has_retractor) {
  static const Anomaly kCycle[4] = {Anomaly::kIdleRetractor, Anomaly::kFailingClipApplier, Anomaly::kLongPhase, Anomaly::kNone};
  const Anomaly a = kCycle[(room + procedure) % 4];
  return a == Anomaly::kIdleRetractor && !has_retractor ? Anomaly::kFailingClipApplier : a;
}

// Moves every interval at or after `from_us` later by delta_us.
void ShiftFrom(analytics::SimulatedProcedure& p, std::int64_t from_us, std::int64_t delta_us) {
  for (auto& i : p.intervals) {
    if (i.start_us >= from_us) i.start_us += delta_us;
    if (i.end_us >= from_us) i.end_us += delta_us;
  }
  p.end_us += delta_us;
}

// A clip applier that misfires: its first use becomes four short uses with the same instrument going out
// and back in (reloaded, replaced), 25 s apart, what the anomaly rules call a repeated exchange.
void MakeClipApplierFail(analytics::SimulatedProcedure& p) {
  auto it = std::find_if(p.intervals.begin(), p.intervals.end(), [](const auto& i) { return i.type == "clip_applier"; });
  if (it == p.intervals.end()) return;
  const analytics::PortInterval first = *it;
  const std::int64_t bout = 40 * kSecond, gap = 25 * kSecond, needed = 4 * bout + 3 * gap;
  if (first.end_us - first.start_us < needed) ShiftFrom(p, first.end_us, needed - (first.end_us - first.start_us));
  p.intervals.erase(std::find_if(p.intervals.begin(), p.intervals.end(),
                                 [&](const auto& i) { return i.type == "clip_applier" && i.start_us == first.start_us; }));
  for (int k = 0; k < 4; ++k) {
    auto bout_interval = first;
    bout_interval.start_us = first.start_us + k * (bout + gap);
    bout_interval.end_us = bout_interval.start_us + bout;
    p.intervals.push_back(bout_interval);
  }
  std::sort(p.intervals.begin(), p.intervals.end(), [](const auto& a, const auto& b) { return a.start_us < b.start_us; });
}

struct TraineeProfile {
  const char* name;
  double initial, ceiling;
};
// Different starting points and ceilings: a fast learner, a steady one, a resident who arrives skilled,
// one who plateaus early.
constexpr TraineeProfile kTrainees[] = {{"Alex Novak", 0.10, 0.90}, {"Sam Ortiz", 0.30, 0.75},
                                        {"Kim Lee", 0.55, 0.95},    {"Jo Brandt", 0.05, 0.55},
                                        {"Ana Ruiz", 0.20, 0.85},   {"Tom Weber", 0.40, 0.70}};

std::string LevelOf(double skill) { return skill < 0.35 ? "novice" : skill < 0.7 ? "intermediate" : "expert"; }

}  // namespace

std::string DemoOptions::Check() const {
  if (rooms < 0 || rooms > 16) return "rooms must be in 0..16";
  if (trainees < 0 || trainees > 32) return "trainees must be in 0..32";
  if (stations < 0 || stations > 8) return "stations must be in 0..8";
  if (rooms == 0 && trainees == 0) return "the demo needs a room or a trainee";
  if (!(speed > 0 && speed <= 200)) return "speed must be in (0, 200]";
  if (!(port_fps >= 0 && port_fps <= 60)) return "port_fps must be in [0, 60] (0: from the frame budget)";
  if (!(vision_cores >= 0 && vision_cores <= 256)) return "vision_cores must be in [0, 256] (0: automatic)";
  if (!(procedure_scale > 0 && procedure_scale <= 10)) return "procedure_scale must be in (0, 10]";
  if (transfers < 1 || transfers > 24) return "transfers must be in 1..24";
  if (!(lab_rate_hz >= 2 && lab_rate_hz <= 30)) return "lab_rate_hz must be in [2, 30]";
  if (!(turnover_s >= 0 && turnover_s <= 3600)) return "turnover_s must be in [0, 3600]";
  return "";
}

// The session calls of the HTTP API, as an OR-management client makes them.
class Demo::Api {
 public:
  Api(const std::string& base_url, const std::string& token) : client_(base_url) {
    client_.set_bearer_token_auth(token);
    client_.set_read_timeout(60, 0);
  }
  json post(const std::string& path, const json& body = json::object()) {
    std::lock_guard lock(mutex_);
    auto res = client_.Post(path.c_str(), body.dump(), "application/json");
    if (!res) throw std::runtime_error("demo: POST " + path + ": " + httplib::to_string(res.error()));
    if (res->status / 100 != 2) throw std::runtime_error("demo: POST " + path + ": " + std::to_string(res->status) + " " + res->body);
    return json::parse(res->body);
  }

 private:
  std::mutex mutex_;
  httplib::Client client_;
};

struct Demo::Budget {
  mutable std::mutex mutex;
  json figures = json::object();
  double target_fps = 0, achieved_fps = 0, cores_used = 0, cores_budget = 0, frame_cost_ms = 0;
};

Demo::Demo(api::Service& service, std::shared_ptr<const DemoWorld> world, ingest::FrameProcessorFactory processors,
           DemoOptions options)
    : service_(service), world_(std::move(world)), processors_(std::move(processors)), options_(options),
      budget_(std::make_shared<Budget>()) {
  if (const auto why = options_.Check(); !why.empty()) throw std::invalid_argument("demo: " + why);
  if (!world_ || !processors_) throw std::invalid_argument("demo: needs a world and a frame-processor factory");
  options_.stations = std::min(options_.stations, options_.trainees);
  if (options_.trainees > 0 && options_.stations == 0) options_.stations = 1;
  auto b = budget_;
  service_.metrics().gauge("st_demo_target_fps_per_port", "Demo: frames per second per simulated camera, target.",
                           [b] { std::lock_guard l(b->mutex); return b->target_fps; });
  service_.metrics().gauge("st_demo_fps_per_port", "Demo: frames per second per simulated camera, achieved (last window).",
                           [b] { std::lock_guard l(b->mutex); return b->achieved_fps; });
  service_.metrics().gauge("st_demo_vision_cores_used", "Demo: CPU cores spent rendering and tracking (last window).",
                           [b] { std::lock_guard l(b->mutex); return b->cores_used; });
  service_.metrics().gauge("st_demo_vision_cores_budget", "Demo: CPU cores the simulated cameras may use.",
                           [b] { std::lock_guard l(b->mutex); return b->cores_budget; });
  service_.metrics().gauge("st_demo_frame_cost_ms", "Demo: CPU milliseconds to render and track one frame, measured at start.",
                           [b] { std::lock_guard l(b->mutex); return b->frame_cost_ms; });
}

Demo::~Demo() { stop(); }

void Demo::setup() {
  store::Store& store = service_.store();
  world_->RegisterInstruments(store);
  const auto model = DefaultCholecystectomyModel();
  for (const auto& t : store.list_procedure_types())
    if (t.name == model.name) procedure_type_ = t.id;
  if (!procedure_type_) procedure_type_ = store.create_procedure_type(model.name, model.mean_total_s * options_.procedure_scale);
  const auto rooms = store.list_rooms();
  const auto room_named = [&](const std::string& name, const std::vector<PortPlace>& places) {
    store::Id id = 0;
    for (const auto& r : rooms)
      if (r.name == name) id = r.id;
    if (!id) id = store.create_room(name);
    const auto have = store.list_ports(id);
    for (const auto& p : places)
      if (std::none_of(have.begin(), have.end(), [&](const auto& h) { return h.name == p.port; }))
        store.create_port(id, p.port, world_->RigJson(p.port));
    return id;
  };
  for (int r = 0; r < options_.rooms; ++r) {
    const int ports = r % 2 == 0 ? 4 : 3;
    rooms_.push_back({room_named("OR " + std::to_string(r + 1), OperatingRoomPorts(ports)), ports});
  }
  for (int s = 0; s < options_.stations; ++s) labs_.push_back(room_named("Skills lab " + std::to_string(s + 1), SkillsLabPorts()));
  const auto existing = store.list_trainees();
  std::mt19937_64 rng(options_.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int k = 0; k < options_.trainees; ++k) {
    Trainee t;
    const std::size_t known = std::size(kTrainees);
    if (static_cast<std::size_t>(k) < known) {
      t.name = kTrainees[k].name;
      t.initial = kTrainees[k].initial;
      t.ceiling = kTrainees[k].ceiling;
    } else {
      t.name = "Trainee " + std::to_string(k + 1);
      t.initial = 0.05 + 0.4 * uni(rng);
      t.ceiling = std::min(1.0, t.initial + 0.3 + 0.4 * uni(rng));
    }
    for (const auto& e : existing)
      if (e.name == t.name) t.id = e.id;
    if (!t.id) t.id = store.create_trainee(t.name, LevelOf(t.initial));
    trainees_.push_back(t);
  }
}

void Demo::measure_frame_cost() {
  // A grasper in a port as the rooms render it: render and track a few frames on this thread.
  const auto place = OperatingRoomPorts(1)[0];
  const TrainingPortScript script(place, TipPath{100.0, {place.work_in_room}}, world_->instrument(kLabLeftCode), kSecond);
  auto processor = processors_(place.port, world_->RigJson(place.port));
  std::vector<double> render_ms, track_ms;
  for (int k = 0; k < 6; ++k) {
    const auto t_us = k * kSecond / 30;
    std::int64_t c0 = ThreadCpuNs();
    ingest::Frame frame;
    frame.image = world_->renderer().Render(RenderedPortSource::Spec(*world_, script.at(t_us), 7 + k)).image;
    frame.index = k;
    frame.t_us = t_us;
    const std::int64_t c1 = ThreadCpuNs();
    processor->process(frame);
    const std::int64_t c2 = ThreadCpuNs();
    if (k == 0) continue;  // first-touch costs (caches, allocations)
    render_ms.push_back((c1 - c0) * 1e-6);
    track_ms.push_back((c2 - c1) * 1e-6);
  }
  std::sort(render_ms.begin(), render_ms.end());
  std::sort(track_ms.begin(), track_ms.end());
  const double render = render_ms[render_ms.size() / 2], track = track_ms[track_ms.size() / 2];
  const double machine = std::max(1u, std::thread::hardware_concurrency());
  const double cores = options_.vision_cores > 0 ? options_.vision_cores : 0.6 * machine;
  int streams = 2 * options_.stations;
  for (const auto& r : rooms_) streams += r.second;
  const double affordable = cores * 1000.0 / ((render + track) * std::max(1, streams));
  const double fps = options_.port_fps > 0 ? options_.port_fps : std::clamp(affordable, 0.5, 10.0);
  std::lock_guard lock(budget_->mutex);
  budget_->frame_cost_ms = render + track;
  budget_->cores_budget = cores;
  budget_->target_fps = fps;
  budget_->figures = {{"frame_cost_ms", render + track}, {"render_ms", render}, {"track_ms", track}, {"streams", streams},
                      {"machine_cores", machine},          {"vision_cores_budget", cores},
                      {"affordable_fps_per_port", affordable}, {"target_fps_per_port", fps},
                      {"speed", options_.speed},           {"lab_rate_hz", options_.lab_rate_hz}};
  if (options_.log)
    std::cerr << "smart-trocar demo: " << rooms_.size() << " operating rooms and " << labs_.size() << " skills-lab stations, "
              << streams << " simulated cameras; one frame costs " << render + track << " ms CPU (render " << render
              << ", track " << track << "); " << cores << " of " << machine << " cores for the cameras -> " << fps
              << " frames/s per camera (affordable " << affordable << ")\n";
}

void Demo::start() {
  if (started_) throw std::logic_error("Demo started twice");
  started_ = true;
  setup();
  std::int64_t token_id = 0;
  const std::string token = auth::CreateToken(service_.store(), auth::Role::kAdmin, std::nullopt, "demo driver (revoked when the demo stops)", &token_id);
  token_id_ = token_id;
  api_ = std::make_unique<Api>(service_.base_url(), token);
  // Sessions a previous demo left running (it was killed, not stopped) would hold their rooms forever:
  // stop them, so that their final analysis is stored and the rooms are free.
  std::set<store::Id> ours(labs_.begin(), labs_.end());
  for (const auto& r : rooms_) ours.insert(r.first);
  store::SessionFilter running;
  running.state = store::SessionState::kRunning;
  running.limit = 1000;
  for (const auto& s : service_.store().list_sessions(running))
    if (ours.count(s.room_id)) api_->post("/api/v1/sessions/" + std::to_string(s.id) + "/stop");
  measure_frame_cost();
  for (std::size_t r = 0; r < rooms_.size(); ++r)
    threads_.emplace_back([this, r] { run_room(static_cast<int>(r), rooms_[r].first, rooms_[r].second); });
  for (std::size_t s = 0; s < labs_.size(); ++s) threads_.emplace_back([this, s] { run_station(static_cast<int>(s), labs_[s]); });
  threads_.emplace_back([this] { monitor(); });
}

void Demo::stop() {
  if (!started_ || stop_->load()) return;
  {
    std::lock_guard lock(wake_mutex_);
    *stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  if (token_id_) service_.store().revoke_token(token_id_);
}

void Demo::pause(double seconds) {
  std::unique_lock lock(wake_mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stop_->load(); });
}

void Demo::run_session(store::Id session_id, store::Id room_id, const std::map<std::string, std::shared_ptr<const PortScript>>& scripts,
                       SourcePacing pacing, const std::string& kind) {
  {
    // The ground truth of the latest sessions only: a lab session's paths take about a megabyte.
    std::lock_guard lock(mutex_);
    truth_[session_id] = scripts;
    while (truth_.size() > 64) truth_.erase(truth_.begin());
  }
  api_->post("/api/v1/sessions/" + std::to_string(session_id) + "/start");
  std::vector<std::shared_ptr<FrameCosts>> cameras;
  const auto ports = service_.store().list_ports(room_id);
  for (const auto& [port, script] : scripts) {
    const auto row = std::find_if(ports.begin(), ports.end(), [&](const auto& p) { return p.name == port; });
    if (row == ports.end()) throw std::runtime_error("demo: room " + std::to_string(room_id) + " has no port " + port);
    auto costs = std::make_shared<FrameCosts>();
    pacing.noise_seed = pacing.noise_seed * 31 + static_cast<std::uint64_t>(session_id);
    ingest::CameraWorkerOptions worker;
    worker.queue_capacity = 2;
    // About one durable commit per camera per second: fsyncs, not pixels, would limit fifteen cameras.
    worker.frames_per_batch = static_cast<std::size_t>(std::clamp(std::lround(pacing.wall_fps), 1L, 10L));
    service_.attach_camera(session_id, port, std::make_unique<RenderedPortSource>(world_, script, pacing, stop_, costs),
                           std::make_unique<TimedProcessor>(processors_(port, row->rig_json), costs), worker);
    cameras.push_back(costs);
    std::lock_guard lock(mutex_);
    cameras_.push_back(costs);
  }
  const auto all_ended = [&] { return std::all_of(cameras.begin(), cameras.end(), [](const auto& c) { return c->ended.load(); }); };
  while (!all_ended()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // Each frame gives one sample once its batch is committed: wait for the last batches (bounded).
  std::uint64_t frames = 0;
  for (const auto& c : cameras) frames += c->frames;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < deadline && static_cast<std::uint64_t>(service_.store().count_samples(session_id)) < frames)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  api_->post("/api/v1/sessions/" + std::to_string(session_id) + "/stop");
  std::lock_guard lock(mutex_);
  finished_[kind].push_back(session_id);
}

void Demo::run_room(int room, store::Id room_id, int ports) {
  try {
    const auto places = OperatingRoomPorts(ports);
    for (int n = 0; !stop_->load(); ++n) {
      const std::uint64_t seed = options_.seed * 1000003 + static_cast<std::uint64_t>(room) * 1009 + static_cast<std::uint64_t>(n);
      const Anomaly anomaly = AnomalyOf(room, n, ports >= 4);
      auto model = DefaultCholecystectomyModel();
      // A long phase: gallbladder dissection drawn from a law three times longer (past its 90th percentile).
      if (anomaly == Anomaly::kLongPhase) model.phases[3].duration.log_mean += std::log(3.0);
      analytics::SimulationOptions sim;
      sim.duration_scale = options_.procedure_scale;
      auto procedure = analytics::SimulateCholecystectomy(model, seed, sim);
      if (anomaly == Anomaly::kFailingClipApplier) MakeClipApplierFail(procedure);
      std::vector<ProcedurePortScript::StillWindow> still;
      if (ports >= 4) {
        // The liver retractor holds the liver up through the epigastric port from early on to near the end.
        const std::int64_t in = Us(90 * options_.procedure_scale), out = procedure.end_us - Us(120 * options_.procedure_scale);
        if (out > in) {
          procedure.intervals.push_back({"P4", "green+yellow", "Liver retractor", "retractor", in, out});
          if (anomaly == Anomaly::kIdleRetractor) {
            const std::int64_t from = in + (out - in) / 4;
            still.push_back({from, std::min(out, from + 8 * 60 * kSecond)});  // 8 min: past the 5-min idle rule
          }
        }
      }
      const std::int64_t end_us = procedure.end_us + Us(30 * options_.procedure_scale);  // the last removal is seen
      std::map<std::string, std::shared_ptr<const PortScript>> scripts;
      for (const auto& place : places)
        scripts[place.port] = std::make_shared<ProcedurePortScript>(place, procedure.intervals, world_->catalog(), end_us,
                                                                    seed + 17, place.port == "P4" ? still : std::vector<ProcedurePortScript::StillWindow>{});
      const json created = api_->post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room_id}, {"procedure_type", procedure_type_}});
      const store::Id id = created["id"].get<store::Id>();
      if (options_.log)
        std::cerr << "smart-trocar demo: OR " << room + 1 << " starts session " << id << ", a cholecystectomy of "
                  << std::lround(static_cast<double>(end_us) * 1e-6 / 60) << " min (anomaly: " << ToString(anomaly) << ")\n";
      SourcePacing pacing;
      {
        std::lock_guard lock(budget_->mutex);
        pacing.wall_fps = budget_->target_fps;
      }
      pacing.speed = options_.speed;
      pacing.noise_seed = seed;
      run_session(id, room_id, scripts, pacing, "procedure");
      pause(options_.turnover_s);
    }
  } catch (const std::exception& e) {
    std::cerr << "smart-trocar demo: OR " << room + 1 << " stopped: " << e.what() << "\n";
  }
}

void Demo::run_station(int station, store::Id room_id) {
  try {
    std::vector<const Trainee*> mine;
    for (std::size_t k = static_cast<std::size_t>(station); k < trainees_.size(); k += labs_.size()) mine.push_back(&trainees_[k]);
    const auto places = SkillsLabPorts();
    for (int n = 0; !stop_->load() && !mine.empty(); ++n) {
      const Trainee& trainee = *mine[static_cast<std::size_t>(n) % mine.size()];
      store::SessionFilter filter;
      filter.trainee_id = trainee.id;
      filter.kind = "training";
      filter.state = store::SessionState::kStopped;
      filter.limit = 1000;
      const int done = static_cast<int>(service_.store().list_sessions(filter).size());
      const double skill = SkillAfter(trainee.initial, trainee.ceiling, done);
      const std::uint64_t seed = options_.seed * 7919 + static_cast<std::uint64_t>(trainee.id) * 104729 + static_cast<std::uint64_t>(done);
      const auto trial = SimulatePegTransfer(skill, options_.transfers, places[0], places[1], seed);
      const std::int64_t end_us = std::max(trial.left.end_us(), trial.right.end_us());
      std::map<std::string, std::shared_ptr<const PortScript>> scripts;
      scripts["P1"] = std::make_shared<TrainingPortScript>(places[0], trial.left, world_->instrument(kLabLeftCode), end_us);
      scripts["P2"] = std::make_shared<TrainingPortScript>(places[1], trial.right, world_->instrument(kLabRightCode), end_us);
      const json created =
          api_->post("/api/v1/sessions", {{"kind", "training"}, {"room", room_id}, {"task", kDemoTask}, {"trainee", trainee.id}});
      const store::Id id = created["id"].get<store::Id>();
      if (options_.log)
        std::cerr << "smart-trocar demo: skills lab " << station + 1 << ": " << trainee.name << " starts peg transfer session "
                  << id << " (session " << done + 1 << ", skill " << std::lround(100 * skill) << " %, " << trial.drops
                  << " drops, " << std::lround(trial.duration_s) << " s)\n";
      SourcePacing pacing;
      {
        std::lock_guard lock(budget_->mutex);
        pacing.wall_fps = budget_->target_fps;
      }
      pacing.sim_step_s = 1.0 / options_.lab_rate_hz;
      pacing.noise_seed = seed;
      run_session(id, room_id, scripts, pacing, "training");
      pause(options_.turnover_s);
    }
  } catch (const std::exception& e) {
    std::cerr << "smart-trocar demo: skills lab " << station + 1 << " stopped: " << e.what() << "\n";
  }
}

void Demo::monitor() {
  const double window_s = 10.0;
  auto last = Clock::now();
  std::int64_t last_ns = SteadyNs();
  double last_cpu = ProcessCpuS();
  std::map<const FrameCosts*, std::array<std::int64_t, 3>> seen;  // frames, render ns, track ns counted so far
  int windows = 0;
  while (!stop_->load()) {
    pause(window_s);
    const auto now = Clock::now();
    const std::int64_t now_ns = SteadyNs();
    const double dt = std::chrono::duration<double>(now - last).count();
    double camera_s = 0;  // seconds cameras were running during the window
    const double cpu = ProcessCpuS();
    std::int64_t frames = 0, render_ns = 0, track_ns = 0;
    int active = 0;
    {
      std::lock_guard lock(mutex_);
      for (const auto& c : cameras_) {
        auto& s = seen[c.get()];
        const std::int64_t f = static_cast<std::int64_t>(c->frames.load()), r = c->render_cpu_ns.load(), t = c->track_cpu_ns.load();
        frames += f - s[0];
        render_ns += r - s[1];
        track_ns += t - s[2];
        s = {f, r, t};
        active += !c->ended.load();
        const std::int64_t from = std::max(last_ns, c->started_ns.load()), to = c->ended.load() ? c->ended_ns.load() : now_ns;
        camera_s += static_cast<double>(std::max<std::int64_t>(0, to - from)) * 1e-9;
      }
      // Ended cameras have been counted in full: forget them.
      std::vector<std::shared_ptr<FrameCosts>> running;
      for (const auto& c : cameras_) {
        if (c->ended.load()) seen.erase(c.get());
        else running.push_back(c);
      }
      cameras_.swap(running);
    }
    const double vision_cores = static_cast<double>(render_ns + track_ns) * 1e-9 / dt;
    const double process_cores = (cpu - last_cpu) / dt;
    const double achieved = camera_s > 0 ? static_cast<double>(frames) / camera_s : 0.0;
    {
      std::lock_guard lock(budget_->mutex);
      budget_->achieved_fps = achieved;
      budget_->cores_used = vision_cores;
      auto& f = budget_->figures;
      f["window_s"] = dt;
      f["active_cameras"] = active;
      f["achieved_fps_per_port"] = achieved;
      f["vision_cores_used"] = vision_cores;
      f["render_cores_used"] = static_cast<double>(render_ns) * 1e-9 / dt;
      f["track_cores_used"] = static_cast<double>(track_ns) * 1e-9 / dt;
      f["vision_cores_remaining"] = budget_->cores_budget - vision_cores;
      f["process_cores_used"] = process_cores;
      f["machine_cores_remaining"] = f["machine_cores"].get<double>() - process_cores;
    }
    if (options_.log && ++windows % 6 == 0) {
      const json f = budget();
      std::cerr << "smart-trocar demo: frame budget: " << active << " cameras at " << achieved << " frames/s each (target "
                << f["target_fps_per_port"] << "), cameras use " << vision_cores << " of " << f["vision_cores_budget"]
                << " cores, the whole process " << process_cores << " cores\n";
    }
    last = now;
    last_ns = now_ns;
    last_cpu = cpu;
  }
}

json Demo::budget() const {
  std::lock_guard lock(budget_->mutex);
  return budget_->figures;
}

std::optional<PortState> Demo::truth(store::Id session_id, const std::string& port, std::int64_t t_us) const {
  std::shared_ptr<const PortScript> script;
  {
    std::lock_guard lock(mutex_);
    auto s = truth_.find(session_id);
    if (s == truth_.end()) return std::nullopt;
    auto p = s->second.find(port);
    if (p == s->second.end()) return std::nullopt;
    script = p->second;
  }
  return script->at(t_us);
}

std::vector<store::Id> Demo::finished(const std::string& kind) const {
  std::lock_guard lock(mutex_);
  auto it = finished_.find(kind);
  return it == finished_.end() ? std::vector<store::Id>{} : it->second;
}

}  // namespace st::server::demo
