#include "server/ingest/jobs.h"

#include <fstream>

#include "server/ingest/camera_source.h"
#include "server/ingest/camera_worker.h"

namespace st::server::ingest {

JobRunner::JobRunner(store::Store& store, IngestPipeline& pipeline, FrameProcessorFactory factory,
                     std::filesystem::path upload_dir)
    : store_(store), pipeline_(pipeline), factory_(std::move(factory)), dir_(std::move(upload_dir)) {}

JobRunner::~JobRunner() { wait_all(); }

void JobRunner::wait_all() {
  std::list<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    threads.swap(threads_);
  }
  for (auto& t : threads) t.join();
}

store::Id JobRunner::submit(store::Id session_id, const std::string& port, const std::string& video_bytes) {
  if (!factory_) throw std::logic_error("JobRunner::submit without a frame processor factory");
  store::Job job;
  job.kind = "video_upload";
  job.state = "queued";
  job.session_id = session_id;
  job.detail_json = nlohmann::json{{"port", port}, {"bytes", video_bytes.size()}}.dump();
  const store::Id id = store_.create_job(job);
  std::filesystem::create_directories(dir_);
  const auto file = dir_ / ("job-" + std::to_string(id) + ".video");
  {
    std::ofstream out(file, std::ios::binary);
    out.write(video_bytes.data(), static_cast<std::streamsize>(video_bytes.size()));
    if (!out) {
      store_.update_job(id, "failed", 0, "cannot save the upload");
      return id;
    }
  }
  std::lock_guard lock(mutex_);
  threads_.emplace_back([this, id, session_id, port, file] { run(id, session_id, port, file); });
  return id;
}

void JobRunner::run(store::Id job_id, store::Id session_id, std::string port, std::filesystem::path file) {
  try {
    store_.update_job(job_id, "running", 0, "");
    std::string rig = "{}";
    if (const auto session = store_.get_session(session_id))
      for (const auto& p : store_.list_ports(session->room_id))
        if (p.name == port) rig = p.rig_json;
    // Job batches take seqs of their own range so that they never collide with a device on the port.
    CameraWorker worker(session_id, port, OpenVideoSource(file.string()), factory_(port, rig),
                        [this](store::IngestBatch b) { pipeline_.ingest(b); }, CameraWorkerOptions{}, job_id << 32);
    worker.start();
    while (!worker.stats().finished) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      store_.update_job(job_id, "running", worker.progress(), "");
    }
    worker.wait();
    const auto stats = worker.stats();
    if (stats.error.empty()) store_.update_job(job_id, "done", 1.0, "");
    else store_.update_job(job_id, "failed", worker.progress(), stats.error);
  } catch (const std::exception& e) {
    store_.update_job(job_id, "failed", 0, e.what());
  }
  std::error_code ec;
  std::filesystem::remove(file, ec);
}

}  // namespace st::server::ingest
