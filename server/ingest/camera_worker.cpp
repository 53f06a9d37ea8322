#include "server/ingest/camera_worker.h"

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <mutex>
#include <stdexcept>

#include "server/auth/tokens.h"

namespace st::server::ingest {

std::string CameraWorkerOptions::Check() const {
  if (queue_capacity < 1) return "queue_capacity must be >= 1";
  if (frames_per_batch < 1) return "frames_per_batch must be >= 1";
  if (stall_timeout_ms < 1) return "stall_timeout_ms must be >= 1";
  if (backoff_initial_ms < 1 || backoff_max_ms < backoff_initial_ms)
    return "backoff_initial_ms must be >= 1 and backoff_max_ms >= backoff_initial_ms";
  if (garbage_limit < 1) return "garbage_limit must be >= 1";
  return "";
}

namespace {

using Clock = std::chrono::steady_clock;

// Runs a source's next() on a thread of its own, one call at a time, so that the reader can wait for a
// frame with a deadline. close() joins the thread when it is idle and abandons it (detached, keeping the
// source alive through the shared pointer) when it is stuck inside next().
// Thread-safety: request/wait/close from one reader thread; the fetch thread is internal.
class Fetcher {
 public:
  enum class Status { kFrame, kEnd, kError, kTimeout };
  struct Result {
    Status status = Status::kTimeout;
    std::optional<Frame> frame;
    std::string error;
    std::optional<double> progress;
  };

  static std::shared_ptr<Fetcher> Start(std::unique_ptr<FrameSource> source) {
    auto f = std::shared_ptr<Fetcher>(new Fetcher(std::move(source)));
    f->thread_ = std::thread([f] { f->loop(); });
    return f;
  }
  ~Fetcher() = default;

  void request() {
    std::lock_guard lock(mutex_);
    wanted_ = true;
    wake_.notify_all();
  }
  Result wait_for(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!done_.wait_for(lock, timeout, [this] { return has_result_; })) return {};
    has_result_ = false;
    return std::move(result_);
  }
  void close() {
    bool busy = false;
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
      busy = busy_ || wanted_;
      wake_.notify_all();
    }
    if (!thread_.joinable()) return;
    if (busy) thread_.detach();  // stuck in (or about to enter) next(): its thread ends when next() returns
    else thread_.join();
  }

 private:
  explicit Fetcher(std::unique_ptr<FrameSource> source) : source_(std::move(source)) {}
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return wanted_ || closing_; });
      if (closing_) return;
      wanted_ = false;
      busy_ = true;
      lock.unlock();
      Result r;
      try {
        r.frame = source_->next();
        r.status = r.frame ? Status::kFrame : Status::kEnd;
        r.progress = source_->progress();
      } catch (const std::exception& e) {
        r.status = Status::kError;
        r.error = e.what();
      }
      lock.lock();
      busy_ = false;
      result_ = std::move(r);
      has_result_ = true;
      done_.notify_all();
    }
  }

  std::unique_ptr<FrameSource> source_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool wanted_ = false, busy_ = false, closing_ = false, has_result_ = false;
  Result result_;
  std::thread thread_;
};

bool SleepUnlessStopped(const std::atomic<bool>& stop, std::chrono::milliseconds total) {
  const auto end = Clock::now() + total;
  while (!stop) {
    const auto now = Clock::now();
    if (now >= end) return true;
    std::this_thread::sleep_for(std::min<Clock::duration>(end - now, std::chrono::milliseconds(20)));
  }
  return false;
}

}  // namespace

CameraWorker::CameraWorker(store::Id session_id, std::string port, std::unique_ptr<FrameSource> source,
                           std::unique_ptr<FrameProcessor> processor, BatchSink sink, CameraWorkerOptions options,
                           std::int64_t first_seq)
    : session_id_(session_id),
      port_(std::move(port)),
      source_(std::move(source)),
      processor_(std::move(processor)),
      sink_(std::move(sink)),
      options_(options),
      live_(source_ && source_->live()),
      next_seq_(first_seq),
      queue_(options.queue_capacity,
             source_ && source_->live() ? BoundedQueue<Frame>::Mode::kDropOldest : BoundedQueue<Frame>::Mode::kBlock) {
  if (!source_ || !processor_ || !sink_) throw std::invalid_argument("CameraWorker needs a source, processor and sink");
  if (const auto why = options_.Check(); !why.empty()) throw std::invalid_argument("CameraWorkerOptions: " + why);
}

CameraWorker::~CameraWorker() { stop(); }

void CameraWorker::start() {
  if (reader_.joinable()) throw std::logic_error("CameraWorker started twice");
  reader_ = std::thread([this] { read_loop(); });
  processor_thread_ = std::thread([this] { process_loop(); });
}

void CameraWorker::stop() {
  stop_ = true;
  if (reader_.joinable()) reader_.join();
  queue_.close();
  if (processor_thread_.joinable()) processor_thread_.join();
}

void CameraWorker::wait() {
  if (reader_.joinable()) reader_.join();
  if (processor_thread_.joinable()) processor_thread_.join();
}

void CameraWorker::emit(const std::string& kind, const std::string& reason, std::int64_t t_us,
                        const std::string& detail_json) {
  if (!event_sink_) return;
  store::Event e;
  e.session_id = session_id_;
  e.port = port_;
  e.t_us = t_us;
  e.kind = kind;
  e.code = reason;
  e.detail_json = detail_json;
  try {
    event_sink_(std::move(e));
  } catch (const std::exception&) {
    ++failures_;  // a lost timeline mark must not stop the camera
  }
}

void CameraWorker::read_loop() {
  auto fetcher = Fetcher::Start(std::move(source_));
  const auto stall = std::chrono::milliseconds(options_.stall_timeout_ms);
  const auto slice = std::min(stall, std::chrono::milliseconds(50));
  int backoff_ms = options_.backoff_initial_ms;
  int garbage_run = 0;
  std::optional<cv::Size> size;
  int type = -1;
  std::int64_t last_t_us = -1, offset_us = 0;
  bool rebase = false;
  auto last_frame_at = Clock::now();  // the last good frame: output times re-base on it after a gap
  auto watch_from = last_frame_at;     // stall detection counts from here
  // The open gap, if any: why, and when (wall clock) it opened.
  std::optional<std::string> gap;
  auto gap_at = Clock::now();
  std::uint64_t gap_reopens = 0;

  auto open_gap = [&](const std::string& reason, const std::string& detail) {
    rebase = true;
    if (gap) return;
    gap = reason;
    gap_at = Clock::now();
    gap_reopens = 0;
    ++gaps_;
    emit("gap", reason, std::max<std::int64_t>(last_t_us, 0),
         nlohmann::json{{"reason", reason}, {"detail", detail}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  };
  // Replaces the fetcher's source through options.reopen, backing off between attempts; false when the
  // worker stopped first.
  auto reconnect = [&]() -> bool {
    fetcher->close();
    fetcher.reset();
    while (!stop_) {
      if (!SleepUnlessStopped(stop_, std::chrono::milliseconds(backoff_ms))) return false;
      backoff_ms = std::min(options_.backoff_max_ms, backoff_ms * 2);
      ++reopen_attempts_;
      ++gap_reopens;
      try {
        auto source = options_.reopen();
        if (!source) continue;
        fetcher = Fetcher::Start(std::move(source));
        ++reopens_;
        watch_from = Clock::now();  // the new source gets a full stall timeout
        return true;
      } catch (const std::exception&) {  // still down: try again after the next back-off
      }
    }
    return false;
  };

  fetcher->request();
  while (!stop_) {
    Fetcher::Result r = fetcher->wait_for(slice);
    if (r.status == Fetcher::Status::kTimeout) {
      if (live_ && Clock::now() - watch_from >= stall) {
        open_gap("stall", "no frame for " + std::to_string(options_.stall_timeout_ms) + " ms");
        if (options_.reopen) {
          if (!reconnect()) break;
          fetcher->request();
        } else {
          watch_from = Clock::now();  // waited out: look again one stall timeout later
        }
      }
      continue;
    }
    if (r.status != Fetcher::Status::kFrame) {
      if (!live_ || !options_.reopen) {
        if (r.status == Fetcher::Status::kError) {
          std::lock_guard lock(error_mutex_);
          error_ = "source: " + r.error;
        }
        break;  // the end of a file, or a live source that cannot be reopened
      }
      open_gap(r.status == Fetcher::Status::kEnd ? "drop" : "error",
               r.status == Fetcher::Status::kEnd ? "the source ended" : r.error);
      if (!reconnect()) break;
      fetcher->request();
      continue;
    }
    Frame frame = std::move(*r.frame);
    if (r.progress) progress_ = *r.progress;
    fetcher->request();  // the next frame is fetched while this one is checked and queued
    // Garbage: nothing decoded, a changed geometry or pixel type, or time that does not move forward.
    bool garbage = frame.image.empty() || frame.t_us < 0 || (size && frame.image.size() != *size) ||
                   (type >= 0 && frame.image.type() != type);
    const auto now = Clock::now();
    if (!garbage && rebase && last_t_us >= 0) {
      const auto waited_us = std::chrono::duration_cast<std::chrono::microseconds>(now - last_frame_at).count();
      offset_us = last_t_us + std::max<std::int64_t>(waited_us, 1) - frame.t_us;
    }
    const std::int64_t t_us = frame.t_us + offset_us;
    if (!garbage && last_t_us >= 0 && t_us <= last_t_us) garbage = true;
    if (garbage) {
      ++garbage_;
      if (++garbage_run >= options_.garbage_limit && live_) {
        garbage_run = 0;
        open_gap("garbage", std::to_string(options_.garbage_limit) + " unusable frames in a row");
        if (options_.reopen) {
          if (!reconnect()) break;
          fetcher->request();
        }
      }
      continue;
    }
    garbage_run = 0;
    rebase = false;
    if (!size) {
      size = frame.image.size();
      type = frame.image.type();
    }
    frame.t_us = t_us;
    if (gap) {
      const double seconds = std::chrono::duration<double>(now - gap_at).count();
      emit("gap_end", *gap, t_us, nlohmann::json{{"reason", *gap}, {"duration_s", seconds}, {"reopens", gap_reopens}}.dump());
      gap.reset();
    }
    backoff_ms = options_.backoff_initial_ms;  // delivering again: the next fault starts the back-off afresh
    last_t_us = t_us;
    last_frame_at = watch_from = now;
    ++read_;
    if (!queue_.push(std::move(frame))) break;
  }
  if (fetcher) fetcher->close();
  queue_.close();  // the processor drains what is queued, then ends
}

void CameraWorker::flush(store::IngestBatch& batch) {
  if (batch.poses.empty() && batch.samples.empty()) return;
  batch.session_id = session_id_;
  batch.port = port_;
  batch.seq = next_seq_++;
  // Worker batches are unique by construction; the hash only has to differ between seqs.
  batch.body_sha256 = auth::Sha256Hex(port_ + "/" + std::to_string(batch.seq) + "/" +
                                      std::to_string(batch.samples.size() + batch.poses.size()));
  sink_(std::move(batch));
  ++batches_;
  batch = {};
}

void CameraWorker::process_loop() {
  store::IngestBatch batch;
  std::size_t frames_in_batch = 0;
  try {
    for (;;) {
      auto frame = queue_.pop(std::chrono::milliseconds(200));
      if (!frame) {
        if (queue_.closed() && queue_.size() == 0) break;
        continue;
      }
      FrameOutput out;
      try {
        out = processor_->process(*frame);
      } catch (const std::exception&) {
        ++failures_;  // one bad frame must not stop the room; it shows as a missing sample
        continue;
      }
      ++processed_;
      if (out.pose) {
        out.pose->t_us = frame->t_us;
        batch.poses.push_back(*out.pose);
      }
      if (out.sample) {
        out.sample->t_us = frame->t_us;
        out.sample->port = port_;
        batch.samples.push_back(std::move(*out.sample));
      }
      if (++frames_in_batch >= options_.frames_per_batch) {
        flush(batch);
        frames_in_batch = 0;
      }
    }
    flush(batch);
  } catch (const std::exception& e) {
    std::lock_guard lock(error_mutex_);
    error_ = std::string("commit: ") + e.what();
    stop_ = true;
    queue_.close();
  }
  if (!live_) {
    std::lock_guard lock(error_mutex_);
    progress_ = error_.empty() ? 1.0 : progress_.load();
  }
  finished_ = true;
}

CameraWorkerStats CameraWorker::stats() const {
  CameraWorkerStats s;
  s.frames_read = read_;
  s.frames_processed = processed_;
  s.frames_dropped = queue_.dropped();
  s.batches = batches_;
  s.failures = failures_;
  s.garbage_frames = garbage_;
  s.gaps = gaps_;
  s.reopen_attempts = reopen_attempts_;
  s.reopens = reopens_;
  s.queue_depth = queue_.size();
  s.finished = finished_;
  std::lock_guard lock(error_mutex_);
  s.error = error_;
  return s;
}

double CameraWorker::progress() const { return progress_; }

}  // namespace st::server::ingest
