// Per-key request rate limit: a token bucket per API key (tokens refill at rate_per_s up to
// burst; a request takes one). Bucket state lives in memory, so a restart forgives everyone:
// the limit protects the server's CPU and disk from one key, it is not an accounting record.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <unordered_map>

namespace apmap::server {

struct RateLimit {
  double rate_per_s = 50.0;  // sustained requests per second per key, > 0
  double burst = 100.0;      // bucket size, requests, ≥ 1
};

class RateLimiter {
 public:
  explicit RateLimiter(RateLimit limit);  // throws std::invalid_argument outside the ranges

  // 0 when key may proceed now (a token is taken); otherwise the whole seconds after which a
  // token will be there (the Retry-After value), ≥ 1.
  int Acquire(std::int64_t key, std::chrono::steady_clock::time_point now);

 private:
  struct Bucket {
    double tokens = 0.0;
    std::chrono::steady_clock::time_point last;
  };
  RateLimit limit_;
  std::mutex mutex_;
  std::unordered_map<std::int64_t, Bucket> buckets_;
};

}  // namespace apmap::server
