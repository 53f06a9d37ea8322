// Fault handling in camera ingest (issue 12): a live source that drops, stalls or returns garbage is
// retried with back-off, the gap is marked in the timeline, and no other room waits for it.
#include <catch2/catch.hpp>

#include <condition_variable>
#include <thread>

#include "server/ingest/camera_worker.h"
#include "tests/server/service_fixture.h"

namespace ingest = st::server::ingest;
using Clock = std::chrono::steady_clock;

namespace {

// A gate that a stalling source blocks on until the test opens it.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  void wait() {
    std::unique_lock lock(m);
    cv.wait(lock, [this] { return open; });
  }
  void release() {
    std::lock_guard lock(m);
    open = true;
    cv.notify_all();
  }
};

// Frame i of a scripted source: what next() does for it.
enum class Step { kGood, kEmpty, kOtherSize, kEnd, kBlock, kThrow };

class ScriptedSource final : public ingest::FrameSource {
 public:
  ScriptedSource(std::function<Step(int)> script, bool live, std::shared_ptr<Gate> gate = nullptr,
                 std::chrono::microseconds pace = {})
      : script_(std::move(script)), live_(live), gate_(std::move(gate)), pace_(pace) {}
  std::optional<ingest::Frame> next() override {
    if (pace_.count()) std::this_thread::sleep_for(pace_);
    const int i = i_++;
    ingest::Frame f;
    f.index = i;
    f.t_us = static_cast<std::int64_t>(i) * 33333;
    switch (script_(i)) {
      case Step::kGood: f.image = cv::Mat(8, 8, CV_8UC3, cv::Scalar(i % 255, 0, 0)); return f;
      case Step::kEmpty: return f;
      case Step::kOtherSize: f.image = cv::Mat(3, 5, CV_8UC3, cv::Scalar(0, 0, 0)); return f;
      case Step::kEnd: return std::nullopt;
      case Step::kBlock:
        gate_->wait();
        return std::nullopt;
      case Step::kThrow: throw std::runtime_error("decoder error");
    }
    return std::nullopt;
  }
  std::optional<double> progress() const override { return std::nullopt; }
  bool live() const override { return live_; }

 private:
  std::function<Step(int)> script_;
  bool live_;
  std::shared_ptr<Gate> gate_;  // shared: an abandoned fetch thread may still be waiting on it
  std::chrono::microseconds pace_;
  int i_ = 0;
};

// One sample per frame; refuses (throws on) anything a worker must never hand on.
class CheckingProcessor final : public ingest::FrameProcessor {
 public:
  ingest::FrameOutput process(const ingest::Frame& frame) override {
    if (frame.image.empty() || frame.image.size() != cv::Size(8, 8)) throw std::logic_error("garbage reached the processor");
    ingest::FrameOutput out;
    st::analytics::InstrumentSample s;
    s.code = "red+blue";
    s.tip_in_room_mm = {0, 0, 0};
    s.confidence = 1;
    out.sample = s;
    return out;
  }
};

struct Collected {
  std::mutex m;
  std::vector<std::int64_t> t_us;
  std::vector<st::server::store::Event> events;
  ingest::CameraWorker::BatchSink batches() {
    return [this](st::server::store::IngestBatch b) {
      std::lock_guard lock(m);
      for (const auto& s : b.samples) t_us.push_back(s.t_us);
    };
  }
  ingest::CameraWorker::EventSink sink() {
    return [this](st::server::store::Event e) {
      std::lock_guard lock(m);
      events.push_back(std::move(e));
    };
  }
  std::size_t samples() {
    std::lock_guard lock(m);
    return t_us.size();
  }
  std::vector<std::string> kinds() {
    std::lock_guard lock(m);
    std::vector<std::string> out;
    for (const auto& e : events) out.push_back(e.kind + ":" + e.code);
    return out;
  }
};

template <class F>
bool WaitFor(F done, int timeout_ms) {
  const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

ingest::CameraWorkerOptions FastOptions() {
  ingest::CameraWorkerOptions o;
  o.frames_per_batch = 1;
  o.queue_capacity = 64;
  // Long enough that a loaded test machine does not see stalls that are not there.
  o.stall_timeout_ms = 400;
  o.backoff_initial_ms = 20;
  o.backoff_max_ms = 160;
  o.garbage_limit = 10;
  return o;
}

}  // namespace

TEST_CASE("a dropped live source is reopened with doubling back-off, the gap marked, time kept growing",
          "[server][ingest][faults]") {
  Collected got;
  std::mutex m;
  std::vector<Clock::time_point> attempts;
  auto options = FastOptions();
  options.reopen = [&]() -> std::unique_ptr<ingest::FrameSource> {
    std::lock_guard lock(m);
    attempts.push_back(Clock::now());
    if (attempts.size() <= 4) throw std::runtime_error("camera offline");
    return std::make_unique<ScriptedSource>([](int) { return Step::kGood; }, true, nullptr, std::chrono::microseconds(2000));
  };
  const auto dropped_at = Clock::now();
  ingest::CameraWorker worker(1, "P1",
                              std::make_unique<ScriptedSource>([](int i) { return i < 20 ? Step::kGood : Step::kEnd; }, true),
                              std::make_unique<CheckingProcessor>(), got.batches(), options);
  worker.set_event_sink(got.sink());
  worker.start();
  REQUIRE(WaitFor([&] { return got.samples() >= 60; }, 5000));
  worker.stop();
  const auto stats = worker.stats();
  CHECK(stats.gaps == 1);
  CHECK(stats.reopen_attempts == 5);
  CHECK(stats.reopens == 1);
  CHECK(stats.failures == 0);
  CHECK(stats.error.empty());
  // Back-off 20, 40, 80, 160, 160 ms between attempts (capped at backoff_max_ms); scheduling may only add.
  REQUIRE(attempts.size() == 5);
  const double expected_ms[] = {20, 40, 80, 160, 160};
  double previous_ms = std::chrono::duration<double, std::milli>(attempts[0] - dropped_at).count();
  CHECK(previous_ms >= 20);
  for (std::size_t i = 1; i < attempts.size(); ++i) {
    const double gap_ms = std::chrono::duration<double, std::milli>(attempts[i] - attempts[i - 1]).count();
    INFO("attempt " << i);
    CHECK(gap_ms >= expected_ms[i] - 1);
    CHECK(gap_ms < expected_ms[i] + 150);
  }
  const auto kinds = got.kinds();
  REQUIRE(kinds.size() == 2);
  CHECK(kinds[0] == "gap:drop");
  CHECK(kinds[1] == "gap_end:drop");
  std::lock_guard lock(got.m);
  CHECK(got.events[0].t_us == 19 * 33333);  // the gap opens at the last good frame
  CHECK(got.events[0].port == "P1");
  CHECK(nlohmann::json::parse(got.events[1].detail_json)["reopens"] == 5);
  // Times keep growing across the reconnect, and the jump covers the outage (>= 460 ms of back-off).
  CHECK(std::is_sorted(got.t_us.begin(), got.t_us.end()));
  CHECK(std::adjacent_find(got.t_us.begin(), got.t_us.end()) == got.t_us.end());
  CHECK(got.t_us[20] - got.t_us[19] >= 460000);
  CHECK(got.events[1].t_us == got.t_us[20]);
}

TEST_CASE("a stalled source opens a gap, is replaced, and never holds up another room or stop()",
          "[server][ingest][faults]") {
  auto gate = std::make_shared<Gate>();
  Collected stalled, other;
  auto options = FastOptions();
  int reopened = 0;
  options.reopen = [&]() -> std::unique_ptr<ingest::FrameSource> {
    ++reopened;
    return std::make_unique<ScriptedSource>([](int) { return Step::kGood; }, true, nullptr, std::chrono::microseconds(2000));
  };
  ingest::CameraWorker a(1, "P1",
                         std::make_unique<ScriptedSource>([](int i) { return i < 10 ? Step::kGood : Step::kBlock; }, true, gate),
                         std::make_unique<CheckingProcessor>(), stalled.batches(), options);
  a.set_event_sink(stalled.sink());
  ingest::CameraWorker b(2, "P1", std::make_unique<ScriptedSource>([](int i) { return i < 300 ? Step::kGood : Step::kEnd; }, false),
                         std::make_unique<CheckingProcessor>(), other.batches(), FastOptions());
  a.start();
  b.start();
  b.wait();  // the other room's whole recording goes through while this one is stuck
  CHECK(other.samples() == 300);
  REQUIRE(WaitFor([&] { return stalled.samples() >= 40; }, 5000));
  CHECK(reopened == 1);
  const auto kinds = stalled.kinds();
  REQUIRE(kinds.size() == 2);
  CHECK(kinds[0] == "gap:stall");
  CHECK(kinds[1] == "gap_end:stall");
  const auto t0 = Clock::now();
  a.stop();
  CHECK(std::chrono::duration<double>(Clock::now() - t0).count() < 0.5);
  CHECK(a.stats().gaps == 1);

  SECTION("without reopen, a stall is waited out and stop() still returns at once") {
    auto forever = std::make_shared<Gate>();
    Collected waited;
    ingest::CameraWorker c(3, "P2",
                           std::make_unique<ScriptedSource>([](int i) { return i < 5 ? Step::kGood : Step::kBlock; }, true, forever),
                           std::make_unique<CheckingProcessor>(), waited.batches(), FastOptions());
    c.set_event_sink(waited.sink());
    c.start();
    REQUIRE(WaitFor([&] { return waited.kinds().size() == 1; }, 2000));
    CHECK(waited.kinds()[0] == "gap:stall");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // two more stall timeouts: still one gap
    CHECK(c.stats().gaps == 1);
    const auto t1 = Clock::now();
    c.stop();
    CHECK(std::chrono::duration<double>(Clock::now() - t1).count() < 0.5);
    CHECK(waited.samples() == 5);
    forever->release();  // the abandoned fetch thread ends and frees its source
  }
  gate->release();
}

TEST_CASE("garbage frames never reach the processor; a run of them is a fault that reopens the source",
          "[server][ingest][faults]") {
  Collected got;
  auto options = FastOptions();
  int reopened = 0;
  options.reopen = [&]() -> std::unique_ptr<ingest::FrameSource> {
    ++reopened;
    return std::make_unique<ScriptedSource>([](int i) { return i < 30 ? Step::kGood : Step::kEnd; }, true);
  };
  // 10 good, a few stray bad ones (dropped, no fault), then a run of 10 wrong-size frames (a fault).
  auto script = [](int i) {
    if (i < 10) return Step::kGood;
    if (i == 10 || i == 12) return Step::kEmpty;
    if (i == 14) return Step::kOtherSize;
    if (i < 20) return Step::kGood;
    return Step::kOtherSize;
  };
  ingest::CameraWorker worker(1, "P1", std::make_unique<ScriptedSource>(script, true), std::make_unique<CheckingProcessor>(),
                              got.batches(), options);
  worker.set_event_sink(got.sink());
  worker.start();
  REQUIRE(WaitFor([&] { return got.samples() >= 17 + 30; }, 5000));
  worker.stop();
  const auto stats = worker.stats();
  CHECK(stats.failures == 0);  // the checking processor never threw
  CHECK(stats.garbage_frames == 3 + 10);
  CHECK(reopened >= 1);
  const auto kinds = got.kinds();
  REQUIRE(kinds.size() >= 2);
  CHECK(kinds[0] == "gap:garbage");
  CHECK(kinds[1] == "gap_end:garbage");
}

TEST_CASE("a service camera that drops shows the gap in the session's events", "[server][ingest][faults]") {
  st::testing::TestService t;
  const auto room = t.post("/api/v1/rooms", {{"name", "OR faults"}}).body["id"];
  const auto id = t.post("/api/v1/sessions", {{"kind", "training"}, {"room", room}, {"task", "peg_transfer"}}).body["id"].get<long long>();
  const std::string base = "/api/v1/sessions/" + std::to_string(id);
  REQUIRE(t.post(base + "/start", nlohmann::json::object()).status == 200);
  auto options = FastOptions();
  options.reopen = [] {
    return std::make_unique<ScriptedSource>([](int) { return Step::kGood; }, true, nullptr, std::chrono::microseconds(2000));
  };
  t.service().attach_camera(id, "P1", std::make_unique<ScriptedSource>([](int i) { return i < 10 ? Step::kGood : Step::kThrow; }, true),
                            std::make_unique<CheckingProcessor>(), options);
  // The live analysis adds its own events (insertions); the gap and its end are among them, in order.
  std::vector<nlohmann::json> gaps;
  REQUIRE(WaitFor([&] {
    gaps.clear();
    const auto reply = t.get(base + "/events");  // a named reply: the loop must not outlive its body
    for (const auto& e : reply.body["events"])
      if (e["kind"] == "gap" || e["kind"] == "gap_end") gaps.push_back(e);
    return gaps.size() >= 2;
  }, 5000));
  CHECK(gaps[0]["kind"] == "gap");
  CHECK(gaps[1]["kind"] == "gap_end");
  CHECK(gaps[0]["port"] == "P1");
  REQUIRE(WaitFor([&] { return t.store().count_samples(id) >= 40; }, 5000));
}
