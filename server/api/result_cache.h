// Final results of stopped sessions, kept serialised in memory: they never change after the stop, and
// metrics, score and timeline are the reads clients repeat most (learning curves, the board's history).
// A bounded LRU; a miss reads the store.
// Thread-safety: ResultCache is thread-safe.
#pragma once
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "server/store/store.h"

namespace st::server::api {

struct CachedResult {
  std::optional<store::Id> trainee_id;  // for the trainee-only-own check
  std::string metrics_body, score_body, timeline_body;  // the exact response bodies
};

class ResultCache {
 public:
  explicit ResultCache(std::size_t capacity = 512) : capacity_(capacity) {}
  // The cached result, or nothing (no store access).
  std::shared_ptr<const CachedResult> peek(store::Id session_id) {
    std::lock_guard lock(mutex_);
    auto it = map_.find(session_id);
    return it == map_.end() ? nullptr : it->second.first;
  }
  // The cached result, or one built by `load` (nothing when the session has no result yet: not cached).
  template <class Load>
  std::shared_ptr<const CachedResult> get(store::Id session_id, Load load) {
    {
      std::lock_guard lock(mutex_);
      auto it = map_.find(session_id);
      if (it != map_.end()) {
        lru_.splice(lru_.begin(), lru_, it->second.second);
        return it->second.first;
      }
    }
    std::optional<CachedResult> loaded = load();
    if (!loaded) return nullptr;
    auto value = std::make_shared<const CachedResult>(std::move(*loaded));
    std::lock_guard lock(mutex_);
    if (map_.count(session_id)) return map_[session_id].first;
    lru_.push_front(session_id);
    map_[session_id] = {value, lru_.begin()};
    while (map_.size() > capacity_) {
      map_.erase(lru_.back());
      lru_.pop_back();
    }
    return value;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::list<store::Id> lru_;
  std::unordered_map<store::Id, std::pair<std::shared_ptr<const CachedResult>, std::list<store::Id>::iterator>> map_;
};

}  // namespace st::server::api
