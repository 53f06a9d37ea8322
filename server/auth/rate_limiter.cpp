#include "server/auth/rate_limiter.h"

#include <stdexcept>

namespace st::server::auth {

std::string AuthRateLimiterOptions::Check() const {
  if (max_failures < 1) return "auth max_failures must be >= 1";
  if (window_s < 1) return "auth window_s must be >= 1";
  if (lockout_s < 1) return "auth lockout_s must be >= 1";
  if (max_addresses < 1) return "auth max_addresses must be >= 1";
  return "";
}

AuthRateLimiter::AuthRateLimiter(AuthRateLimiterOptions options) : options_(options) {
  if (const auto why = options_.Check(); !why.empty()) throw std::invalid_argument(why);
}

namespace {
int CeilSeconds(std::chrono::steady_clock::duration d) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(d).count();
  return ms <= 0 ? 0 : static_cast<int>((ms + 999) / 1000);
}
}  // namespace

int AuthRateLimiter::retry_after_s(const std::string& address, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(address);
  if (it == entries_.end()) return 0;
  return CeilSeconds(it->second.locked_until - now);
}

int AuthRateLimiter::record_failure(const std::string& address, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (entries_.size() >= options_.max_addresses && !entries_.count(address)) forget_expired(now);
  Entry& e = entries_[address];
  e.last_seen = now;
  const auto window = std::chrono::seconds(options_.window_s);
  while (!e.failures.empty() && now - e.failures.front() >= window) e.failures.pop_front();
  e.failures.push_back(now);
  if (static_cast<int>(e.failures.size()) >= options_.max_failures) {
    e.locked_until = now + std::chrono::seconds(options_.lockout_s);
    e.failures.clear();  // the lockout is the penalty; afterwards the address starts afresh
  }
  return CeilSeconds(e.locked_until - now);
}

std::size_t AuthRateLimiter::tracked() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

void AuthRateLimiter::forget_expired(Clock::time_point now) {
  const auto window = std::chrono::seconds(options_.window_s);
  for (auto it = entries_.begin(); it != entries_.end();) {
    const bool idle = now - it->second.last_seen >= window && it->second.locked_until <= now;
    it = idle ? entries_.erase(it) : std::next(it);
  }
  // Still full (a flood of fresh addresses): drop the least recently seen one.
  if (entries_.size() >= options_.max_addresses) {
    auto oldest = entries_.begin();
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->second.last_seen < oldest->second.last_seen) oldest = it;
    entries_.erase(oldest);
  }
}

}  // namespace st::server::auth
