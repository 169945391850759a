// The embedded server's queue: jobs in a store folder (service/job_store.hpp), a FIFO in memory, and
// `devices.size()` worker threads in this process, each binding on its own device (one VulkanContext
// per worker for the life of the server; null: the CPU path). A restart re-queues the jobs that were
// queued and re-runs those that were running; a job that was running at 3 stops of the server (it may
// be what crashes it) fails instead of running a 4th time. Finished jobs and their files are removed
// after the result TTL. A watchdog cancels binds that run longer than the job timeout.
#pragma once
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "service/backend.hpp"
#include "service/job_runner.hpp"

namespace aiw {

struct LocalConfig {
  std::string store_dir;
  std::vector<VulkanContext*> devices;  // one per worker thread (null: CPU); empty: no worker (tests)
  int max_queue = 64;
  double job_timeout_s = 600;
  double result_ttl_s = 86400;
  int threads = 0;            // CPU threads per bind (0: all cores)
  int max_resolution = 1024;  // re-checks stored options on restart
  int max_attempts = 3;       // server stops while running a job before it fails
  Metrics* metrics = nullptr;
  bool quiet = false;
};

class LocalBackend : public JobBackend {
 public:
  // Opens the store and recovers its jobs, then starts the workers. Throws aiw::Error(Output).
  explicit LocalBackend(LocalConfig config);
  ~LocalBackend() override;  // stops: running binds are interrupted and stay queued for the next start

  std::pair<JobView, bool> submit(Submission submission) override;
  std::optional<JobView> find(const std::string& id) override;
  std::optional<std::string> artifact(const std::string& id, Artifact what) override;
  std::optional<JobView> cancel(const std::string& id) override;
  bool ready(std::string& why) override;
  MetricsGauges gauges() override;
  VulkanContext* local_device() override { return config_.devices.empty() ? nullptr : config_.devices[0]; }

 private:
  struct Entry {
    JobRecord record;
    std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
    bool timed_out = false;
  };
  LocalConfig config_;
  JobStore store_;
  std::mutex mutex_;  // guards everything below
  std::condition_variable wake_, watchdog_wake_;
  std::map<std::string, Entry> jobs_;
  std::deque<std::string> queue_;
  std::map<std::string, std::string> idempotency_;  // key -> id
  uint64_t next_seq_ = 1;
  double mean_bind_s_ = 0;
  bool stopping_ = false;
  std::mutex save_mutex_;  // one status write at a time
  std::vector<std::thread> workers_;
  std::thread watchdog_;

  void recover();
  void save(const JobRecord& record);
  JobView view_locked(const Entry& e) const;
  int position_locked(const std::string& id) const;
  void worker_loop(size_t index);
  void run_one(const JobRecord& started, const std::shared_ptr<std::atomic<bool>>& cancel, VulkanContext* gpu);
  void finish(const std::string& id, const BindJobResult& result);
  void watchdog_loop();
  void log(const std::string& line) const;
};

}  // namespace aiw
