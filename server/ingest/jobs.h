// Uploaded recordings processed as jobs: the video body is saved beside the database, a CameraWorker in
// blocking mode (nothing dropped) runs it through the port's FrameProcessor into the session, and the
// job row carries state and progress (GET /api/v1/jobs/{id}).
// Thread-safety: JobRunner is thread-safe; each job runs on its own thread.
#pragma once
#include <filesystem>
#include <list>
#include <memory>
#include <mutex>
#include <thread>

#include "server/ingest/frame_processor.h"
#include "server/ingest/pipeline.h"

namespace st::server::ingest {

class JobRunner {
 public:
  // factory may be empty: uploads are then refused (no vision pipeline in this build).
  JobRunner(store::Store& store, IngestPipeline& pipeline, FrameProcessorFactory factory,
            std::filesystem::path upload_dir);
  ~JobRunner();  // waits for running jobs
  bool available() const { return static_cast<bool>(factory_); }
  // Saves the video and starts the job; returns its id.
  store::Id submit(store::Id session_id, const std::string& port, const std::string& video_bytes);
  void wait_all();

 private:
  void run(store::Id job_id, store::Id session_id, std::string port, std::filesystem::path file);
  store::Store& store_;
  IngestPipeline& pipeline_;
  FrameProcessorFactory factory_;
  std::filesystem::path dir_;
  std::mutex mutex_;
  std::list<std::thread> threads_;
};

}  // namespace st::server::ingest
