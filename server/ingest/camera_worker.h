// One ingest worker per camera stream (DESIGN.md, "Concurrency"): a reader thread pulls frames from the
// source into a bounded queue (drop-oldest for live sources, counted; blocking for files), a processing
// thread runs the port's FrameProcessor on each frame and hands the outputs, a few frames at a time, to
// a batch sink (normally IngestPipeline::ingest) as sequence-numbered batches.
// Thread-safety: start(), stop() and stats() may be called from any thread; the processor is used by the
// worker's processing thread only.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "server/ingest/bounded_queue.h"
#include "server/ingest/frame_processor.h"
#include "server/store/records.h"

namespace st::server::ingest {

struct CameraWorkerOptions {
  // Frames between the reader and the processor. 4 frames = 133 ms at 30 Hz: enough to absorb jitter,
  // short enough that a live board is never more than that behind.
  std::size_t queue_capacity = 4;
  // Frames per committed batch. 3 at 30 Hz commits every 100 ms.
  std::size_t frames_per_batch = 3;
  std::string Check() const;
};

struct CameraWorkerStats {
  std::uint64_t frames_read = 0, frames_processed = 0, frames_dropped = 0, batches = 0, failures = 0;
  std::size_t queue_depth = 0;
  bool finished = false;
  std::string error;  // why the worker stopped early, empty otherwise
};

class CameraWorker {
 public:
  // Called with each batch; returns normally when it is committed. A throw stops the worker.
  using BatchSink = std::function<void(store::IngestBatch batch)>;

  // first_seq: the seq of the first batch (a restarted worker continues after the last committed one).
  CameraWorker(store::Id session_id, std::string port, std::unique_ptr<FrameSource> source,
               std::unique_ptr<FrameProcessor> processor, BatchSink sink, CameraWorkerOptions options = {},
               std::int64_t first_seq = 0);
  ~CameraWorker();  // stop()
  void start();
  // Stops reading, processes what is queued, commits the last partial batch, joins both threads.
  void stop();
  // Waits until the source is exhausted and everything is committed (finite sources).
  void wait();
  CameraWorkerStats stats() const;
  double progress() const;  // 0..1 for finite sources, 0 for live ones

 private:
  void read_loop();
  void process_loop();
  void flush(store::IngestBatch& batch);

  store::Id session_id_;
  std::string port_;
  std::unique_ptr<FrameSource> source_;
  std::unique_ptr<FrameProcessor> processor_;
  BatchSink sink_;
  CameraWorkerOptions options_;
  std::int64_t next_seq_;
  BoundedQueue<Frame> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> read_{0}, processed_{0}, batches_{0}, failures_{0};
  std::atomic<bool> finished_{false};
  std::atomic<double> progress_{0.0};
  mutable std::mutex error_mutex_;
  std::string error_;
  std::thread reader_, processor_thread_;
};

}  // namespace st::server::ingest
