#include "server/ingest/camera_worker.h"

#include <stdexcept>

#include "server/auth/tokens.h"

namespace st::server::ingest {

std::string CameraWorkerOptions::Check() const {
  if (queue_capacity < 1) return "queue_capacity must be >= 1";
  if (frames_per_batch < 1) return "frames_per_batch must be >= 1";
  return "";
}

CameraWorker::CameraWorker(store::Id session_id, std::string port, std::unique_ptr<FrameSource> source,
                           std::unique_ptr<FrameProcessor> processor, BatchSink sink, CameraWorkerOptions options,
                           std::int64_t first_seq)
    : session_id_(session_id),
      port_(std::move(port)),
      source_(std::move(source)),
      processor_(std::move(processor)),
      sink_(std::move(sink)),
      options_(options),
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

void CameraWorker::read_loop() {
  while (!stop_) {
    std::optional<Frame> frame;
    try {
      frame = source_->next();
    } catch (const std::exception& e) {
      std::lock_guard lock(error_mutex_);
      error_ = std::string("source: ") + e.what();
      break;
    }
    if (!frame) break;
    ++read_;
    if (const auto p = source_->progress()) progress_ = *p;
    if (!queue_.push(std::move(*frame))) break;
  }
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
  if (!source_->live()) progress_ = error_.empty() ? 1.0 : progress_.load();
  finished_ = true;
}

CameraWorkerStats CameraWorker::stats() const {
  CameraWorkerStats s;
  s.frames_read = read_;
  s.frames_processed = processed_;
  s.frames_dropped = queue_.dropped();
  s.batches = batches_;
  s.failures = failures_;
  s.queue_depth = queue_.size();
  s.finished = finished_;
  std::lock_guard lock(error_mutex_);
  s.error = error_;
  return s;
}

double CameraWorker::progress() const { return progress_; }

}  // namespace st::server::ingest
