// Camera ingest workers: bounded queues that drop the oldest frame for live sources (and count it),
// lose nothing for files, batch outputs by frames_per_batch, and end in the same pipeline as devices.
#include <catch2/catch.hpp>

#include <thread>

#include "server/ingest/camera_worker.h"
#include "tests/server/service_fixture.h"

namespace ingest = st::server::ingest;

namespace {

// n small frames as fast as the reader takes them.
class CountingSource final : public ingest::FrameSource {
 public:
  CountingSource(int n, bool live) : n_(n), live_(live) {}
  std::optional<ingest::Frame> next() override {
    if (i_ >= n_) return std::nullopt;
    ingest::Frame f;
    f.image = cv::Mat(4, 4, CV_8UC3, cv::Scalar(i_ % 255, 0, 0));
    f.index = i_;
    f.t_us = static_cast<std::int64_t>(i_) * 33333;
    ++i_;
    return f;
  }
  std::optional<double> progress() const override { return static_cast<double>(i_) / n_; }
  bool live() const override { return live_; }

 private:
  int n_, i_ = 0;
  bool live_;
};

// Emits one sample per frame carrying the frame index in insertion_mm; slow on purpose.
class SlowProcessor final : public ingest::FrameProcessor {
 public:
  explicit SlowProcessor(std::chrono::microseconds cost) : cost_(cost) {}
  ingest::FrameOutput process(const ingest::Frame& frame) override {
    std::this_thread::sleep_for(cost_);
    ingest::FrameOutput out;
    st::analytics::InstrumentSample s;
    s.code = "red+blue";
    s.insertion_mm = static_cast<double>(frame.index);
    s.tip_in_room_mm = {static_cast<double>(frame.index), 0, 0};
    s.confidence = 1;
    out.sample = s;
    return out;
  }

 private:
  std::chrono::microseconds cost_;
};

}  // namespace

TEST_CASE("a live source behind a slow processor drops the oldest frames, counts them and keeps the newest",
          "[server][ingest]") {
  std::vector<st::server::store::IngestBatch> batches;
  std::mutex m;
  ingest::CameraWorkerOptions options;
  options.queue_capacity = 2;
  options.frames_per_batch = 3;
  ingest::CameraWorker worker(1, "P1", std::make_unique<CountingSource>(300, /*live=*/true),
                              std::make_unique<SlowProcessor>(std::chrono::microseconds(2000)),
                              [&](st::server::store::IngestBatch b) {
                                std::lock_guard lock(m);
                                batches.push_back(std::move(b));
                              },
                              options);
  worker.start();
  worker.wait();
  const auto stats = worker.stats();
  CHECK(stats.frames_read == 300);
  CHECK(stats.frames_dropped > 0);
  CHECK(stats.frames_processed + stats.frames_dropped == 300);
  std::vector<double> indices;
  for (const auto& b : batches) {
    CHECK(b.samples.size() <= 3);
    CHECK(b.port == "P1");
    for (const auto& s : b.samples) indices.push_back(s.insertion_mm);
  }
  REQUIRE(indices.size() == stats.frames_processed);
  CHECK(std::is_sorted(indices.begin(), indices.end()));
  CHECK(indices.back() == 299);  // the newest frame is never the one dropped
  for (std::size_t i = 1; i < batches.size(); ++i) CHECK(batches[i].seq == batches[i - 1].seq + 1);
}

TEST_CASE("a file source loses no frame: the reader waits for the processor", "[server][ingest]") {
  std::size_t samples = 0, batches = 0;
  ingest::CameraWorkerOptions options;
  options.queue_capacity = 2;
  options.frames_per_batch = 4;
  ingest::CameraWorker worker(1, "P2", std::make_unique<CountingSource>(50, /*live=*/false),
                              std::make_unique<SlowProcessor>(std::chrono::microseconds(500)),
                              [&](st::server::store::IngestBatch b) {
                                samples += b.samples.size();
                                ++batches;
                              },
                              options);
  worker.start();
  worker.wait();
  CHECK(worker.stats().frames_dropped == 0);
  CHECK(samples == 50);
  CHECK(batches == 13);  // 12 full batches of 4 and the last partial one
  CHECK(worker.progress() == 1.0);
}

TEST_CASE("camera workers feed the same pipeline as devices: samples stored, metrics on stop", "[server][ingest]") {
  st::testing::TestService t;
  const auto room = t.post("/api/v1/rooms", {{"name", "OR cam"}}).body["id"];
  const auto id =
      t.post("/api/v1/sessions", {{"kind", "training"}, {"room", room}, {"task", "peg_transfer"}}).body["id"].get<long long>();
  const std::string base = "/api/v1/sessions/" + std::to_string(id);
  REQUIRE(t.post(base + "/start", nlohmann::json::object()).status == 200);
  t.service().attach_camera(id, "P1", std::make_unique<CountingSource>(60, false),
                            std::make_unique<SlowProcessor>(std::chrono::microseconds(0)));
  for (int i = 0; i < 200 && t.store().count_samples(id) < 60; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  CHECK(t.store().count_samples(id) == 60);
  REQUIRE(t.post(base + "/stop", nlohmann::json::object()).status == 200);
  const auto metrics = t.get(base + "/metrics");
  REQUIRE(metrics.status == 200);
  // The tip moves 1 mm per frame; the path counts from the confirmed insertion (3rd frame) on.
  CHECK(metrics.body["metrics"]["ports"]["P1"]["path_length_mm"].get<double>() == Approx(59 - 2));
}
