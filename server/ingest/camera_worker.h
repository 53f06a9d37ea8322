// One ingest worker per camera stream (DESIGN.md, "Concurrency"): a reader thread pulls frames from the
// source into a bounded queue (drop-oldest for live sources, counted; blocking for files), a processing
// thread runs the port's FrameProcessor on each frame and hands the outputs, a few frames at a time, to
// a batch sink (normally IngestPipeline::ingest) as sequence-numbered batches.
//
// Faults of live sources (issue 12): a source that stalls (no frame for stall_timeout_ms), drops (next()
// returns nothing or throws) or returns garbage (empty frames, a changed size or type, time going
// backwards; garbage_limit in a row) opens a gap: an event "gap" goes to the event sink (the timeline)
// at the last good time, and "gap_end" when frames flow again. With `reopen`, the source is replaced,
// retried with exponential back-off until it delivers (or the worker stops). Each call of the source's
// next() runs on a fetch thread of its own, so that a source blocked inside next() never blocks stop(),
// the other rooms, or the rest of this worker: a stalled source is abandoned, not waited for.
// Output times of a live source are re-based on the wall clock after a gap, so that they keep growing
// across reconnects (a reopened source counts its frames from 0 again).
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
  // Live sources: no frame for this long is a stall, milliseconds. 2 s is 60 frames at 30 Hz, far beyond
  // decoder jitter, short enough that the board shows the camera as gone while it matters.
  int stall_timeout_ms = 2000;
  // Back-off between reopen attempts: doubles from initial to max, milliseconds. 100 ms retries a
  // dropped RTSP connection at once; 5 s keeps a dead camera from burning a core on reconnects.
  int backoff_initial_ms = 100;
  int backoff_max_ms = 5000;
  // Unusable frames in a row that count as a fault of the source (1 s at 30 Hz); fewer are just dropped.
  int garbage_limit = 30;
  // Opens the source again after a drop, stall or garbage (live sources). Nothing: a drop ends the
  // worker (the FrameSource contract), a stall is waited out, garbage frames are dropped. May throw;
  // a throw is a failed attempt, retried after the back-off.
  std::function<std::unique_ptr<FrameSource>()> reopen;
  std::string Check() const;
};

struct CameraWorkerStats {
  std::uint64_t frames_read = 0, frames_processed = 0, frames_dropped = 0, batches = 0, failures = 0;
  std::uint64_t garbage_frames = 0;  // frames refused as unusable
  std::uint64_t gaps = 0;            // faults of the source (stall, drop, garbage), each one gap event
  std::uint64_t reopen_attempts = 0, reopens = 0;  // tries of options.reopen, and the ones that worked
  std::size_t queue_depth = 0;
  bool finished = false;
  std::string error;  // why the worker stopped early, empty otherwise
};

class CameraWorker {
 public:
  // Called with each batch; returns normally when it is committed. A throw stops the worker.
  using BatchSink = std::function<void(store::IngestBatch batch)>;
  // Receives the worker's timeline events ("gap", "gap_end"); session_id, port and t_us are filled.
  // Called from the worker's reader thread; a throw is counted as a failure and otherwise ignored.
  using EventSink = std::function<void(store::Event event)>;

  // first_seq: the seq of the first batch (a restarted worker continues after the last committed one).
  CameraWorker(store::Id session_id, std::string port, std::unique_ptr<FrameSource> source,
               std::unique_ptr<FrameProcessor> processor, BatchSink sink, CameraWorkerOptions options = {},
               std::int64_t first_seq = 0);
  ~CameraWorker();  // stop()
  // Before start(): where gap events go (nothing: they are only counted).
  void set_event_sink(EventSink sink) { event_sink_ = std::move(sink); }
  void start();
  // Stops reading, processes what is queued, commits the last partial batch, joins both threads.
  void stop();
  // Waits until the source is exhausted and everything is committed (finite sources).
  void wait();
  CameraWorkerStats stats() const;
  double progress() const;  // 0..1 for finite sources, 0 for live ones

 private:
  void read_loop();
  void emit(const std::string& kind, const std::string& reason, std::int64_t t_us, const std::string& detail_json);
  void process_loop();
  void flush(store::IngestBatch& batch);

  store::Id session_id_;
  std::string port_;
  std::unique_ptr<FrameSource> source_;
  std::unique_ptr<FrameProcessor> processor_;
  BatchSink sink_;
  EventSink event_sink_;
  CameraWorkerOptions options_;
  bool live_ = false;
  std::int64_t next_seq_;
  BoundedQueue<Frame> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> read_{0}, processed_{0}, batches_{0}, failures_{0};
  std::atomic<std::uint64_t> garbage_{0}, gaps_{0}, reopen_attempts_{0}, reopens_{0};
  std::atomic<bool> finished_{false};
  std::atomic<double> progress_{0.0};
  mutable std::mutex error_mutex_;
  std::string error_;
  std::thread reader_, processor_thread_;
};

}  // namespace st::server::ingest
