// A bounded queue between two ingest stages (DESIGN.md, "Concurrency"). Live sources use drop-oldest:
// a full queue discards its oldest item and counts it, so a slow stage never makes a camera fall behind
// real time. Offline sources (uploaded files) use blocking mode: nothing is lost, the reader waits.
// Thread-safety: BoundedQueue is thread-safe.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

namespace st::server::ingest {

template <class T>
class BoundedQueue {
 public:
  enum class Mode { kDropOldest, kBlock };
  BoundedQueue(std::size_t capacity, Mode mode) : capacity_(capacity < 1 ? 1 : capacity), mode_(mode) {}

  // Returns false when the queue is closed.
  bool push(T item) {
    std::unique_lock lock(mutex_);
    if (mode_ == Mode::kBlock) not_full_.wait(lock, [this] { return closed_ || queue_.size() < capacity_; });
    if (closed_) return false;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(std::move(item));
    lock.unlock();
    not_empty_.notify_one();
    return true;
  }

  // The next item; nothing once closed and drained, or after timeout.
  std::optional<T> pop(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    not_empty_.wait_for(lock, timeout, [this] { return closed_ || !queue_.empty(); });
    if (queue_.empty()) return std::nullopt;
    T item = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    not_full_.notify_one();
    return item;
  }

  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }
  bool closed() const {
    std::lock_guard lock(mutex_);
    return closed_;
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }
  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  std::size_t capacity_;
  Mode mode_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<T> queue_;
  bool closed_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace st::server::ingest
