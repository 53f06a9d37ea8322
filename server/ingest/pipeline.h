// Where every ingest path ends (edge-device posts, camera workers, upload jobs): a validated batch is
// committed durably, then fed to its session's live analysis, whose events and alerts are stored and
// published to the room's and the board's event streams. Also owns the session lifecycle hooks: live
// analysis starts with a session and the final analysis is computed and stored when it stops.
// Thread-safety: IngestPipeline is thread-safe; batches of different sessions proceed in parallel, the
// live analysis of one session is serialised.
#pragma once
#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <mutex>

#include "server/analysis/session_analyzer.h"
#include "server/api/event_hub.h"
#include "server/api/prometheus.h"
#include "server/store/store.h"

namespace st::server::ingest {

class IngestPipeline {
 public:
  // Re-creates the live analysis of sessions left running by a previous process from their stored samples.
  IngestPipeline(store::Store& store, const analysis::SessionAnalyzer& analyzer, api::EventHub& hub,
                 api::Metrics& metrics);

  // Commits the batch (returns only after it is durable, or with the outcome saying nothing was written),
  // then runs live analysis for a committed batch. Throws StoreError when the store fails.
  store::BatchOutcome ingest(const store::IngestBatch& batch);

  // Session lifecycle, called after the state change is committed.
  void on_started(const store::Session& session);
  // Computes and stores the final analysis; returns it.
  analysis::SessionAnalysis on_stopped(const store::Session& session);

  // The coordinator's board: every room with its running session's live status.
  nlohmann::json board();
  // Live status of a running session with its prediction history ("predictions"), or null.
  nlohmann::json live_status(store::Id session_id);

  analysis::SessionInfo info_of(const store::Session& session);

 private:
  struct Live {
    std::mutex mutex;
    store::Id room_id = 0;
    std::unique_ptr<analysis::LiveAnalysis> analysis;
    std::size_t alerts = 0;
    // Each new end-of-procedure prediction, in order, for the room page's history (live_status()).
    std::vector<nlohmann::json> predictions;
  };
  std::shared_ptr<Live> live_of(store::Id session_id);  // null when the session is not running
  std::shared_ptr<Live> start_live(const store::Session& session, bool replay);
  void publish(store::Id room_id, store::Id session_id, const std::string& event, const nlohmann::json& data);

  store::Store& store_;
  const analysis::SessionAnalyzer& analyzer_;
  api::EventHub& hub_;
  api::Metrics& metrics_;
  std::mutex mutex_;
  std::map<store::Id, std::shared_ptr<Live>> live_;
};

}  // namespace st::server::ingest
