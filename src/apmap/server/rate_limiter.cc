#include "apmap/server/rate_limiter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apmap::server {

RateLimiter::RateLimiter(RateLimit limit) : limit_(limit) {
  if (!(limit.rate_per_s > 0.0) || !(limit.burst >= 1.0)) {
    throw std::invalid_argument("rate limit: rate_per_s > 0 and burst >= 1 required");
  }
}

int RateLimiter::Acquire(std::int64_t key, std::chrono::steady_clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto [it, inserted] = buckets_.try_emplace(key, Bucket{limit_.burst, now});
  Bucket& b = it->second;
  if (!inserted) {
    const double elapsed_s = std::chrono::duration<double>(now - b.last).count();
    b.tokens = std::min(limit_.burst, b.tokens + std::max(0.0, elapsed_s) * limit_.rate_per_s);
    b.last = now;
  }
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    return 0;
  }
  const double wait_s = (1.0 - b.tokens) / limit_.rate_per_s;
  return std::max(1, static_cast<int>(std::ceil(wait_s)));
}

}  // namespace apmap::server
