// A simulated trocar camera: a FrameSource whose frames are rendered (vision/render's TrocarRenderer:
// the poster on the ceiling, the instrument's disc marker and shaft, blur and sensor noise) from a port
// script's state at the frame's session time. Frames come at most wall_fps per wall-clock second. Session
// time either follows the wall clock times the demo's speed (operating rooms: the board keeps pace with a
// clock), or advances a fixed step per frame (the skills lab: motion metrics need an even sample rate,
// so the session runs as fast as the frame budget allows).
// Also a FrameProcessor decorator that counts the CPU time of tracking, for the frame budget.
// Thread-safety: a source is used by its worker's reader thread only; FrameCosts is thread-safe.
#pragma once
#include <atomic>
#include <chrono>
#include <memory>

#include "server/demo/demo_world.h"
#include "server/demo/port_script.h"
#include "server/ingest/frame_processor.h"

namespace st::server::demo {

// One simulated camera's counts: frames, CPU time spent rendering them (the simulated camera) and
// tracking them (the vision pipeline), and whether its source has ended.
struct FrameCosts {
  std::atomic<std::uint64_t> frames{0};
  std::atomic<std::int64_t> render_cpu_ns{0}, track_cpu_ns{0};
  std::atomic<bool> ended{false};
  // Steady-clock times (ns since its epoch) of the source's start and end, for the achieved frame rate.
  std::atomic<std::int64_t> started_ns{0}, ended_ns{0};
};

// Steady-clock now, ns.
std::int64_t SteadyNs();

struct SourcePacing {
  double wall_fps = 2.0;   // most frames per wall-clock second
  double speed = 1.0;      // session seconds per wall second (sim_step_s == 0)
  double sim_step_s = 0;   // > 0: each frame advances session time by this much instead
  std::uint64_t noise_seed = 1;
  std::string Check() const;
};

// The thread's CPU time, ns.
std::int64_t ThreadCpuNs();

class RenderedPortSource final : public ingest::FrameSource {
 public:
  // stop: when set, the source ends at its next frame (the demo is stopping).
  RenderedPortSource(std::shared_ptr<const DemoWorld> world, std::shared_ptr<const PortScript> script, SourcePacing pacing,
                     std::shared_ptr<const std::atomic<bool>> stop, std::shared_ptr<FrameCosts> costs);
  std::optional<ingest::Frame> next() override;
  std::optional<double> progress() const override;
  bool live() const override { return false; }  // rendered frames are never dropped: the clock waits

  // The frame spec of session time t_us (also what the demo's test compares against).
  static vision::TrocarFrameSpec Spec(const DemoWorld& world, const PortState& state, std::uint64_t noise_seed);

 private:
  std::shared_ptr<const DemoWorld> world_;
  std::shared_ptr<const PortScript> script_;
  SourcePacing pacing_;
  std::shared_ptr<const std::atomic<bool>> stop_;
  std::shared_ptr<FrameCosts> costs_;
  std::chrono::steady_clock::time_point start_;
  std::int64_t index_ = 0, last_t_us_ = -1;
};

class TimedProcessor final : public ingest::FrameProcessor {
 public:
  TimedProcessor(std::unique_ptr<ingest::FrameProcessor> inner, std::shared_ptr<FrameCosts> costs);
  ingest::FrameOutput process(const ingest::Frame& frame) override;

 private:
  std::unique_ptr<ingest::FrameProcessor> inner_;
  std::shared_ptr<FrameCosts> costs_;
};

}  // namespace st::server::demo
