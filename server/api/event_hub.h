// Fan-out of live updates to Server-Sent-Event clients, by channel ("board", "room/7"). Each subscriber
// has a bounded queue: a slow client loses its oldest messages (counted), never slows ingest down.
// Thread-safety: EventHub and Subscription are thread-safe.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace st::server::api {

class Subscription {
 public:
  explicit Subscription(std::size_t capacity) : capacity_(capacity) {}
  // The next message (an SSE frame "event: ...\ndata: ...\n\n"), or nothing after `timeout` or close.
  std::optional<std::string> next(std::chrono::milliseconds timeout);
  void push(const std::string& frame);
  void close();
  bool closed() const;
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::string> queue_;
  bool closed_ = false;
  std::atomic<std::uint64_t> dropped_{0};
};

class EventHub {
 public:
  explicit EventHub(std::size_t queue_capacity = 256) : capacity_(queue_capacity) {}
  std::shared_ptr<Subscription> subscribe(const std::string& channel);
  // Sends an event to every live subscriber of the channel; data is one line of JSON.
  void publish(const std::string& channel, const std::string& event, const std::string& data);
  bool has_subscribers(const std::string& channel);
  std::size_t subscribers();
  std::uint64_t dropped();  // messages dropped for slow clients, over all subscribers so far
  // Ends every stream (at shutdown); later subscriptions start closed.
  void close();

 private:
  void prune_locked();
  std::size_t capacity_;
  std::mutex mutex_;
  std::multimap<std::string, std::weak_ptr<Subscription>> subs_;
  std::uint64_t dropped_gone_ = 0;
  bool closed_ = false;
};

}  // namespace st::server::api
