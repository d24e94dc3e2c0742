#include "apmap/server/metrics.h"

#include <fmt/format.h>

namespace apmap::server {

void Metrics::Request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  Histogram& h = latency_[route];
  for (std::size_t i = 0; i < kBucketsS.size(); ++i) {
    if (seconds <= kBucketsS[i]) ++h.buckets[i];
  }
  ++h.count;
  h.sum_s += seconds;
}

void Metrics::Batch(std::size_t accepted, std::size_t rejected) {
  std::lock_guard lock(mutex_);
  ++batches_;
  accepted_ += accepted;
  rejected_ += rejected;
}

std::string Metrics::Render() const {
  std::lock_guard lock(mutex_);
  std::string out;
  auto it = std::back_inserter(out);
  out += "# HELP apmap_http_requests_total HTTP requests by route and status code.\n";
  out += "# TYPE apmap_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    fmt::format_to(it, "apmap_http_requests_total{{route=\"{}\",code=\"{}\"}} {}\n", key.first,
                   key.second, n);
  }
  out += "# HELP apmap_http_request_duration_seconds Request latency by route.\n";
  out += "# TYPE apmap_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    for (std::size_t i = 0; i < kBucketsS.size(); ++i) {
      fmt::format_to(it,
                     "apmap_http_request_duration_seconds_bucket{{route=\"{}\",le=\"{}\"}} {}\n",
                     route, kBucketsS[i], h.buckets[i]);
    }
    fmt::format_to(it,
                   "apmap_http_request_duration_seconds_bucket{{route=\"{}\",le=\"+Inf\"}} {}\n",
                   route, h.count);
    fmt::format_to(it, "apmap_http_request_duration_seconds_sum{{route=\"{}\"}} {}\n", route,
                   h.sum_s);
    fmt::format_to(it, "apmap_http_request_duration_seconds_count{{route=\"{}\"}} {}\n", route,
                   h.count);
  }
  out += "# HELP apmap_batches_total Measurement batches stored since start.\n";
  out += "# TYPE apmap_batches_total counter\n";
  fmt::format_to(it, "apmap_batches_total {}\n", batches_);
  out += "# HELP apmap_measurements_accepted_total Rows stored since start.\n";
  out += "# TYPE apmap_measurements_accepted_total counter\n";
  fmt::format_to(it, "apmap_measurements_accepted_total {}\n", accepted_);
  out += "# HELP apmap_measurements_rejected_total Rows rejected since start.\n";
  out += "# TYPE apmap_measurements_rejected_total counter\n";
  fmt::format_to(it, "apmap_measurements_rejected_total {}\n", rejected_);
  return out;
}

}  // namespace apmap::server
