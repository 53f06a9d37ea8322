// Rate limiting of failed authentications per client address: after `max_failures` failures within
// `window_s` an address is refused (HTTP 429) for `lockout_s`, whatever token it sends, so that guessing
// tokens over the network costs hours per thousand tries. Successful requests do not reset the count:
// an attacker holding one valid token must not be able to launder guesses with it.
// Thread-safety: an AuthRateLimiter is thread-safe.
#pragma once
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <unordered_map>

namespace st::server::auth {

struct AuthRateLimiterOptions {
  // Failures an address may have within the window before it is locked out. 10 covers a user mistyping a
  // token a few times and a dashboard retrying after a revocation; a guesser gets 10 tries a minute.
  int max_failures = 10;
  // Sliding window over which failures are counted, seconds.
  int window_s = 60;
  // How long a locked-out address is refused, seconds (sent as Retry-After).
  int lockout_s = 60;
  // Addresses tracked at most; beyond it the oldest-idle entries are forgotten (bounded memory under a
  // spoofed-source flood; a real TCP peer cannot spoof its address to us).
  std::size_t max_addresses = 65536;
  std::string Check() const;
};

class AuthRateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit AuthRateLimiter(AuthRateLimiterOptions options = {});  // throws std::invalid_argument

  // Seconds the address must wait before trying again, 0 when it may try now.
  int retry_after_s(const std::string& address, Clock::time_point now = Clock::now());
  // Counts one failed authentication of the address; returns retry_after_s afterwards.
  int record_failure(const std::string& address, Clock::time_point now = Clock::now());
  std::size_t tracked() const;

 private:
  struct Entry {
    std::deque<Clock::time_point> failures;
    Clock::time_point locked_until{};
    Clock::time_point last_seen{};
  };
  void forget_expired(Clock::time_point now);
  AuthRateLimiterOptions options_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
};

}  // namespace st::server::auth
