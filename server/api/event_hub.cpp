#include "server/api/event_hub.h"

namespace st::server::api {

std::optional<std::string> Subscription::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [this] { return closed_ || !queue_.empty(); });
  if (queue_.empty()) return std::nullopt;
  std::string frame = std::move(queue_.front());
  queue_.pop_front();
  return frame;
}

void Subscription::push(const std::string& frame) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      dropped_.fetch_add(1);
    }
    queue_.push_back(frame);
  }
  ready_.notify_one();
}

void Subscription::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

bool Subscription::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::shared_ptr<Subscription> EventHub::subscribe(const std::string& channel) {
  auto sub = std::make_shared<Subscription>(capacity_);
  std::lock_guard lock(mutex_);
  if (closed_) sub->close();
  prune_locked();
  subs_.emplace(channel, sub);
  return sub;
}

void EventHub::publish(const std::string& channel, const std::string& event, const std::string& data) {
  std::vector<std::shared_ptr<Subscription>> targets;
  {
    std::lock_guard lock(mutex_);
    auto [lo, hi] = subs_.equal_range(channel);
    for (auto it = lo; it != hi; ++it)
      if (auto s = it->second.lock()) targets.push_back(std::move(s));
  }
  if (targets.empty()) return;
  const std::string frame = "event: " + event + "\ndata: " + data + "\n\n";
  for (auto& s : targets) s->push(frame);
}

bool EventHub::has_subscribers(const std::string& channel) {
  std::lock_guard lock(mutex_);
  auto [lo, hi] = subs_.equal_range(channel);
  for (auto it = lo; it != hi; ++it)
    if (!it->second.expired()) return true;
  return false;
}

std::size_t EventHub::subscribers() {
  std::lock_guard lock(mutex_);
  prune_locked();
  return subs_.size();
}

std::uint64_t EventHub::dropped() {
  std::lock_guard lock(mutex_);
  std::uint64_t n = dropped_gone_;
  for (auto& [_, w] : subs_)
    if (auto s = w.lock()) n += s->dropped();
  return n;
}

void EventHub::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  for (auto& [_, w] : subs_)
    if (auto s = w.lock()) s->close();
}

void EventHub::prune_locked() {
  for (auto it = subs_.begin(); it != subs_.end();) {
    if (it->second.expired()) it = subs_.erase(it);
    else ++it;
  }
}

}  // namespace st::server::api
