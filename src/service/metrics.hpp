// The service's Prometheus metrics (text format 0.0.4, GET /metrics): counters and a histogram this
// process updates, plus gauges its job backend reports when scraped.
#pragma once
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace aiw {

// What the backend knows at scrape time.
struct MetricsGauges {
  std::map<std::string, int64_t> jobs_by_state;  // state name -> jobs
  int64_t queue_depth = 0;
  int64_t running = 0;
  uint64_t device_memory_bytes = 0;  // held by this process's workers' devices
  int workers = 0;
};

class Metrics {
 public:
  Metrics();
  void job_finished(const std::string& state, double bind_seconds);  // bind_seconds < 0: no bind ran
  void bytes_in(uint64_t n) { bytes_in_ += n; }
  void bytes_out(uint64_t n) { bytes_out_ += n; }
  void request(int status);
  std::string render(const MetricsGauges& gauges) const;

 private:
  mutable std::mutex mutex_;
  std::vector<double> bounds_;     // histogram bucket upper bounds, seconds
  std::vector<uint64_t> buckets_;  // cumulative counts are made when rendering
  double seconds_sum_ = 0;
  uint64_t seconds_count_ = 0;
  std::map<std::string, uint64_t> finished_;  // final state -> count
  std::map<int, uint64_t> requests_;          // HTTP status -> count
  std::atomic<uint64_t> bytes_in_{0}, bytes_out_{0};
};

}  // namespace aiw
