// `smart-trocar serve --demo`: a hospital at work, through the real pipeline. Operating rooms run
// simulated laparoscopic cholecystectomies one after another (analytics/timeline's simulator with the
// procedure model of schema/procedure_cholecystectomy.json: phase durations and per-port instrument use),
// with an occasional anomaly (a phase running long, a clip applier failing and exchanged again and again,
// a liver retractor held still); a skills lab has simulated trainees doing FLS peg transfers, improving
// along learning curves. Every port is a simulated trocar camera whose frames are rendered
// (rendered_source.h) and tracked by the service's FrameProcessor (the vision pipeline) in a camera
// worker of the service (Service::attach_camera), so its samples, events, alerts, metrics and scores are
// made exactly as a real camera's are. Sessions are created, started and stopped through the HTTP API
// with a token of the demo's own, revoked when the demo stops.
//
// Frame budget: the cost of one frame (render + track, CPU) is measured at start; each port then gets
// vision_cores / (cost x ports) frames per wall second, and the achieved rate, the CPU used and what
// remains are measured while it runs (budget(), the st_demo_* gauges of /metrics, a line on stderr a
// minute).
// Thread-safety: start() and stop() are called by the owner; budget(), truth() and finished() from any thread.
#pragma once
#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/api/service.h"
#include "server/demo/demo_world.h"
#include "server/demo/port_script.h"
#include "server/demo/rendered_source.h"

namespace st::server::demo {

struct DemoOptions {
  int rooms = 3;                 // operating rooms (ports: 4, 3, 4, 3, ...)
  int trainees = 4;              // simulated trainees of the skills lab
  int stations = 2;              // skills-lab stations (two ports each); at most `trainees`
  double speed = 8.0;            // operating rooms: session seconds per wall second (a 30 min procedure in ~4 min)
  double port_fps = 0;           // frames per wall second per port; 0: from the measured frame budget
  double vision_cores = 0;       // CPU cores the cameras may use; 0: 60 % of the machine's (the rest serves)
  double procedure_scale = 1.0;  // stretch of every phase duration (the test shortens procedures)
  int transfers = 6;             // objects per peg-transfer session
  double lab_rate_hz = 5.0;      // skills-lab frames per session second (the cohort is built at this rate)
  double turnover_s = 15.0;      // wall seconds between two sessions of a room or station
  bool log = true;               // budget lines on stderr
  std::uint64_t seed = 1;
  std::string Check() const;
};

class Demo {
 public:
  // processors: the service's FrameProcessorFactory (the same one uploads and camera workers use).
  // Throws std::invalid_argument for bad options.
  Demo(api::Service& service, std::shared_ptr<const DemoWorld> world, ingest::FrameProcessorFactory processors,
       DemoOptions options);
  ~Demo();  // stop()

  // Creates the rooms, ports, instruments, procedure type and trainees that are missing, measures the
  // frame cost and starts the rooms and stations. The service must be started.
  void start();
  // Cameras end at their next frame, running sessions are stopped (final analysis stored), threads joined.
  void stop();

  // The frame budget: cost per frame, target and achieved frames per second per port, cores used and left.
  nlohmann::json budget() const;
  // What the port's camera was rendered from at session time t_us (nothing for an unknown session/port).
  std::optional<PortState> truth(store::Id session_id, const std::string& port, std::int64_t t_us) const;
  // Sessions the demo has stopped, of kind "procedure" or "training".
  std::vector<store::Id> finished(const std::string& kind) const;

 private:
  struct Trainee {
    store::Id id = 0;
    std::string name;
    double initial = 0.1, ceiling = 0.9;
  };
  struct Budget;
  class Api;

  void setup();
  void measure_frame_cost();
  void run_room(int room, store::Id room_id, int ports);
  void run_station(int station, store::Id room_id);
  // Attaches one simulated camera per script, waits for the cameras and their samples, stops the session.
  void run_session(store::Id session_id, store::Id room_id, const std::map<std::string, std::shared_ptr<const PortScript>>& scripts,
                   SourcePacing pacing, const std::string& kind);
  void monitor();
  void pause(double seconds);

  api::Service& service_;
  std::shared_ptr<const DemoWorld> world_;
  ingest::FrameProcessorFactory processors_;
  DemoOptions options_;
  std::shared_ptr<std::atomic<bool>> stop_ = std::make_shared<std::atomic<bool>>(false);
  std::unique_ptr<Api> api_;
  store::Id token_id_ = 0;
  store::Id procedure_type_ = 0;
  std::vector<std::pair<store::Id, int>> rooms_;  // id, ports
  std::vector<store::Id> labs_;
  std::vector<Trainee> trainees_;
  std::shared_ptr<Budget> budget_;
  std::vector<std::thread> threads_;
  mutable std::mutex mutex_;
  std::map<store::Id, std::map<std::string, std::shared_ptr<const PortScript>>> truth_;
  std::map<std::string, std::vector<store::Id>> finished_;
  std::vector<std::shared_ptr<FrameCosts>> cameras_;  // running or not yet counted by the monitor
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool started_ = false;
};

}  // namespace st::server::demo
