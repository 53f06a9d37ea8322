#include "server/demo/rendered_source.h"

#include <ctime>
#include <stdexcept>
#include <thread>

namespace st::server::demo {

std::string SourcePacing::Check() const {
  if (!(wall_fps > 0 && wall_fps <= 120)) return "wall_fps must be in (0, 120]";
  if (!(speed > 0 && speed <= 1000)) return "speed must be in (0, 1000]";
  if (!(sim_step_s >= 0 && sim_step_s <= 60)) return "sim_step_s must be in [0, 60]";
  return "";
}

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::int64_t ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

RenderedPortSource::RenderedPortSource(std::shared_ptr<const DemoWorld> world, std::shared_ptr<const PortScript> script,
                                       SourcePacing pacing, std::shared_ptr<const std::atomic<bool>> stop,
                                       std::shared_ptr<FrameCosts> costs)
    : world_(std::move(world)), script_(std::move(script)), pacing_(pacing), stop_(std::move(stop)), costs_(std::move(costs)),
      start_(std::chrono::steady_clock::now()) {
  if (!world_ || !script_ || !stop_ || !costs_) throw std::invalid_argument("RenderedPortSource needs a world, script, stop flag and costs");
  if (const auto why = pacing_.Check(); !why.empty()) throw std::invalid_argument("SourcePacing: " + why);
  costs_->started_ns = SteadyNs();
}

vision::TrocarFrameSpec RenderedPortSource::Spec(const DemoWorld& world, const PortState& state, std::uint64_t noise_seed) {
  vision::TrocarFrameSpec spec;
  spec.room_from_camera = state.room_from_trocar * world.trocar_from_camera();
  spec.trocar_from_camera = world.trocar_from_camera();
  spec.instrument = state.instrument;
  // A clean OR camera: slight lens blur and sensor noise; the standard conditions' harder cases (gain,
  // colour temperature, occluders, JPEG) are the vision tests' business.
  spec.imaging.blur_sigma_px = 0.6;
  spec.imaging.noise_sigma = 2.0;
  spec.imaging.noise_seed = noise_seed;
  return spec;
}

std::optional<ingest::Frame> RenderedPortSource::next() {
  using Clock = std::chrono::steady_clock;
  const auto tick = start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(index_ / pacing_.wall_fps));
  // Sleep in short steps so that a stopping demo is not kept waiting by a slow frame rate.
  const auto end = [this]() -> std::optional<ingest::Frame> {
    costs_->ended_ns = SteadyNs();
    costs_->ended = true;
    return std::nullopt;
  };
  while (Clock::now() < tick) {
    if (stop_->load()) return end();
    std::this_thread::sleep_for(std::min<Clock::duration>(tick - Clock::now(), std::chrono::milliseconds(100)));
  }
  if (stop_->load()) return end();
  std::int64_t t_us = 0;
  if (pacing_.sim_step_s > 0) {
    t_us = static_cast<std::int64_t>(static_cast<double>(index_) * pacing_.sim_step_s * 1e6);
  } else {
    t_us = static_cast<std::int64_t>(std::chrono::duration<double>(Clock::now() - start_).count() * pacing_.speed * 1e6);
    t_us = std::max(t_us, last_t_us_ + 1);  // strictly increasing per stream
  }
  if (t_us > script_->end_us()) return end();
  const std::int64_t cpu0 = ThreadCpuNs();
  ingest::Frame frame;
  try {
    const PortState state = script_->at(t_us);
    frame.image = world_->renderer().Render(Spec(*world_, state, pacing_.noise_seed * 1000003 + static_cast<std::uint64_t>(index_))).image;
  } catch (...) {
    costs_->ended_ns = SteadyNs();
    costs_->ended = true;  // the worker stops on a throwing source; the demo must not wait for it
    throw;
  }
  frame.index = index_++;
  frame.t_us = t_us;
  last_t_us_ = t_us;
  costs_->render_cpu_ns += ThreadCpuNs() - cpu0;
  costs_->frames++;
  return frame;
}

std::optional<double> RenderedPortSource::progress() const {
  const double end = static_cast<double>(std::max<std::int64_t>(1, script_->end_us()));
  return std::min(1.0, static_cast<double>(std::max<std::int64_t>(0, last_t_us_)) / end);
}

TimedProcessor::TimedProcessor(std::unique_ptr<ingest::FrameProcessor> inner, std::shared_ptr<FrameCosts> costs)
    : inner_(std::move(inner)), costs_(std::move(costs)) {
  if (!inner_ || !costs_) throw std::invalid_argument("TimedProcessor needs a processor and costs");
}

ingest::FrameOutput TimedProcessor::process(const ingest::Frame& frame) {
  const std::int64_t cpu0 = ThreadCpuNs();
  auto out = inner_->process(frame);
  costs_->track_cpu_ns += ThreadCpuNs() - cpu0;
  return out;
}

}  // namespace st::server::demo
