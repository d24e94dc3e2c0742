// The server's Prometheus metrics (text exposition format 0.0.4,
// https://prometheus.io/docs/instrumenting/exposition_formats/): requests by route and status,
// a request-latency histogram per route, batches and measurements accepted; the store's gauges
// (pending jobs, stored measurements, APs) are added when the page is rendered.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace apmap::server {

class Metrics {
 public:
  // Latency bucket upper bounds, s: 1 ms … 10 s (geolocate's goal is 5 ms, an ingest of 8 MiB
  // takes seconds).
  static constexpr std::array<double, 12> kBucketsS = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                       0.1,   0.25,   0.5,   1.0,  2.5,   10.0};

  void Request(const std::string& route, int status, double seconds);
  void Batch(std::size_t accepted, std::size_t rejected);
  // The text of the counters above; gauges are "name value" lines appended by the caller.
  std::string Render() const;

 private:
  struct Histogram {
    std::array<std::uint64_t, kBucketsS.size()> buckets{};
    std::uint64_t count = 0;
    double sum_s = 0.0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  std::uint64_t batches_ = 0, accepted_ = 0, rejected_ = 0;
};

}  // namespace apmap::server
