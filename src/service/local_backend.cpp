#include "service/local_backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "service/job_id.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

LocalBackend::LocalBackend(LocalConfig config) : config_(std::move(config)), store_(config_.store_dir) {
  recover();
  for (size_t i = 0; i < config_.devices.size(); ++i) workers_.emplace_back([this, i] { worker_loop(i); });
  watchdog_ = std::thread([this] { watchdog_loop(); });
}

LocalBackend::~LocalBackend() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    for (auto& [id, e] : jobs_)
      if (e.record.state == JobState::Running) e.cancel->store(true);
  }
  wake_.notify_all();
  watchdog_wake_.notify_all();
  for (auto& t : workers_) t.join();
  watchdog_.join();
}

void LocalBackend::log(const std::string& line) const {
  if (!config_.quiet) std::fprintf(stderr, "aiw serve: %s\n", line.c_str());
}

void LocalBackend::save(const JobRecord& record) {
  std::lock_guard<std::mutex> lock(save_mutex_);
  store_.save(record);
}

// Jobs of an earlier run: finished ones are kept (until their TTL), queued ones queue again in their
// order, running ones were interrupted and run again, unless this was their max_attempts-th start.
void LocalBackend::recover() {
  std::vector<std::string> problems;
  std::vector<JobRecord> records = store_.load_all(problems);
  for (const auto& p : problems) log("store: " + p);
  std::sort(records.begin(), records.end(), [](const JobRecord& a, const JobRecord& b) { return a.seq < b.seq; });
  int requeued = 0, rerun = 0;
  for (JobRecord& r : records) {
    next_seq_ = std::max(next_seq_, r.seq + 1);
    if (r.state == JobState::Running) {
      if (r.attempts >= config_.max_attempts) {
        r.state = JobState::Failed;
        r.finished = unix_now();
        r.failure = JobFailure{"worker_lost",
                               "the server stopped " + std::to_string(r.attempts) +
                                   " times while binding this job (killed, crashed or lost power); it is not run again",
                               int(ErrorKind::Internal)};
        save(r);
      } else {
        r.state = JobState::Queued;
        r.stage.clear();
        r.fraction = 0;
        save(r);
        ++rerun;
      }
    }
    if (r.state == JobState::Queued) {
      queue_.push_back(r.id);
      ++requeued;
    }
    if (!r.idempotency_key.empty()) idempotency_[r.idempotency_key] = r.id;
    jobs_[r.id].record = std::move(r);
  }
  if (!records.empty())
    log("store " + config_.store_dir + ": " + std::to_string(records.size()) + " jobs, " + std::to_string(requeued) +
        " queued again (" + std::to_string(rerun) + " were running)");
}

int LocalBackend::position_locked(const std::string& id) const {
  const auto it = std::find(queue_.begin(), queue_.end(), id);
  return it == queue_.end() ? -1 : int(it - queue_.begin());
}

JobView LocalBackend::view_locked(const Entry& e) const { return {e.record, position_locked(e.record.id)}; }

std::pair<JobView, bool> LocalBackend::submit(Submission s) {
  JobRecord r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!s.idempotency_key.empty()) {
      const auto known = idempotency_.find(s.idempotency_key);
      if (known != idempotency_.end() && jobs_.count(known->second))
        return {view_locked(jobs_.at(known->second)), true};
    }
    if (int(queue_.size()) >= config_.max_queue) {
      const double per_job = mean_bind_s_ > 0 ? mean_bind_s_ : 10.0;
      const int workers = std::max<int>(1, int(config_.devices.size()));
      throw QueueFull("the queue is full (" + std::to_string(queue_.size()) + " jobs, --max-queue " +
                          std::to_string(config_.max_queue) + "); retry later",
                      std::max(1, int(std::ceil(per_job / workers))));
    }
    r.id = new_job_id();
    r.seq = next_seq_++;
  }
  r.created = unix_now();
  r.options = s.options.to_json();
  r.anatomy = s.anatomy.has_value();
  r.input_bytes = s.input.size();
  r.idempotency_key = s.idempotency_key;
  {
    std::lock_guard<std::mutex> lock(save_mutex_);
    store_.create(r, s.input, s.anatomy ? &*s.anatomy : nullptr);  // on disk before it is visible
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!r.idempotency_key.empty()) idempotency_[r.idempotency_key] = r.id;
  Entry& e = jobs_[r.id];
  e.record = r;
  queue_.push_back(r.id);
  wake_.notify_one();
  return {view_locked(e), false};
}

std::optional<JobView> LocalBackend::find(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return view_locked(it->second);
}

std::optional<std::string> LocalBackend::artifact(const std::string& id, Artifact what) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end() || it->second.record.state != JobState::Done) return std::nullopt;
  }
  return store_.read(id, what);
}

std::optional<JobView> LocalBackend::cancel(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  Entry& e = it->second;
  if (e.record.state == JobState::Queued) {
    queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
    e.record.state = JobState::Cancelled;
    e.record.finished = unix_now();
    save(e.record);
    if (config_.metrics) config_.metrics->job_finished("cancelled", -1);
  } else if (e.record.state == JobState::Running) {
    e.cancel->store(true);
  }
  return view_locked(e);
}

bool LocalBackend::ready(std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (config_.devices.empty()) {
    why = "no worker";
    return false;
  }
  if (int(queue_.size()) >= config_.max_queue) {
    why = "the queue is full (" + std::to_string(queue_.size()) + " jobs)";
    return false;
  }
  return true;
}

MetricsGauges LocalBackend::gauges() {
  MetricsGauges g;
  std::lock_guard<std::mutex> lock(mutex_);
  for (JobState s : {JobState::Queued, JobState::Running, JobState::Done, JobState::Failed, JobState::Cancelled})
    g.jobs_by_state[state_name(s)] = 0;
  for (const auto& [id, e] : jobs_) ++g.jobs_by_state[state_name(e.record.state)];
  g.queue_depth = int64_t(queue_.size());
  g.running = g.jobs_by_state["running"];
  g.workers = int(config_.devices.size());
  for (VulkanContext* d : config_.devices)
    if (d) g.device_memory_bytes += d->allocated_bytes();
  return g;
}

void LocalBackend::worker_loop(size_t index) {
  for (;;) {
    JobRecord started;
    std::shared_ptr<std::atomic<bool>> cancel;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      Entry& e = jobs_.at(queue_.front());
      queue_.pop_front();
      e.record.state = JobState::Running;  // in the same step as leaving the queue: cancel() sees one or the other
      e.record.started = unix_now();
      e.record.attempts += 1;
      e.record.worker = "local-" + std::to_string(index);
      e.record.stage = "starting";
      e.record.fraction = 0;
      cancel = e.cancel;
      started = e.record;
    }
    run_one(started, cancel, config_.devices[index]);
  }
}

// One job: everything it throws is caught here, so a bad job fails alone.
void LocalBackend::run_one(const JobRecord& started, const std::shared_ptr<std::atomic<bool>>& cancel,
                           VulkanContext* gpu) {
  const std::string id = started.id;
  BindJobResult result;
  try {
    save(started);  // a crash from here on counts as an attempt
    const auto input = store_.read(id, Artifact::Input);
    if (!input) fail(ErrorKind::Internal, "the job's input is missing from the store");
    const std::optional<AnatomyFiles> anatomy = started.anatomy ? store_.read_anatomy(id) : std::nullopt;
    if (started.anatomy && !anatomy) fail(ErrorKind::Internal, "the job's anatomy files are missing from the store");
    const JobOptions options = job_options_from_json(started.options, 2048);
    Progress progress(false);
    progress.set_cancel_flag(cancel.get());
    progress.set_sink([this, id](const std::string& stage, double fraction) {
      std::lock_guard<std::mutex> lock(mutex_);
      Entry& e = jobs_.at(id);
      e.record.stage = stage;
      e.record.fraction = fraction;
    });
    if (gpu) gpu->reset_peak_allocated();
    result = run_service_job(options, *input, anatomy, gpu, config_.threads, progress);
  } catch (const Error& e) {
    result.error = BindJobError{e.kind(), e.what(), false};
  } catch (const std::exception& e) {
    result.error = BindJobError{ErrorKind::Internal, e.what(), true};
  }
  finish(id, result);
}

void LocalBackend::finish(const std::string& id, const BindJobResult& result) {
  bool shutting_down = false, timed_out = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutting_down = stopping_;
    timed_out = jobs_.at(id).timed_out;
  }
  const bool cancelled = result.error && result.error->kind == ErrorKind::Cancelled;
  JobRecord r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    r = jobs_.at(id).record;
  }
  if (cancelled && shutting_down && !timed_out) {  // the server is stopping: run it again next time
    r.state = JobState::Queued;
    r.attempts -= 1;
    r.stage.clear();
    r.fraction = 0;
    save(r);
    return;
  }
  r.finished = unix_now();  // a job that did not finish keeps the stage and fraction it stopped at
  r.warnings = result.warnings;
  r.bind_seconds = result.seconds;
  if (!result.error) {
    try {
      const std::string report = result.report.dump(2) + "\n";
      {
        std::lock_guard<std::mutex> lock(save_mutex_);
        store_.save_outputs(id, result.glb, report, result.preview_png);
      }
      r.state = JobState::Done;
      r.stage.clear();
      r.fraction = 1;
      r.result_bytes = result.glb.size();
      r.has_preview = !result.preview_png.empty();
    } catch (const Error& e) {
      r.state = JobState::Failed;
      r.failure = failure_of(e.kind(), e.what());
    }
  } else if (cancelled && timed_out) {
    r.state = JobState::Failed;
    r.failure = JobFailure{"timeout",
                           "the bind ran longer than the server's job timeout (" +
                               std::to_string(int(config_.job_timeout_s)) + " s); lower the resolution",
                           int(ErrorKind::Cancelled)};
  } else if (cancelled) {
    r.state = JobState::Cancelled;
  } else {
    r.state = JobState::Failed;
    r.failure =
        failure_of(result.error->kind, (result.error->unexpected ? "internal error: " : "") + result.error->message);
  }
  try {
    save(r);
  } catch (const Error& e) {
    log("job " + id + ": " + e.what());
  }
  if (config_.metrics) config_.metrics->job_finished(state_name(r.state), result.seconds > 0 ? result.seconds : -1);
  std::lock_guard<std::mutex> lock(mutex_);
  if (r.state == JobState::Done)
    mean_bind_s_ = mean_bind_s_ > 0 ? 0.8 * mean_bind_s_ + 0.2 * r.bind_seconds : r.bind_seconds;
  jobs_.at(id).record = r;
}

// Cancels binds past the job timeout (checked five times a second) and forgets finished jobs past the
// result TTL, files included.
void LocalBackend::watchdog_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    watchdog_wake_.wait_for(lock, std::chrono::milliseconds(200));
    const double now = unix_now();
    std::vector<std::string> expired;
    for (auto& [id, e] : jobs_) {
      const JobRecord& r = e.record;
      if (r.state == JobState::Running && config_.job_timeout_s > 0 && now - r.started > config_.job_timeout_s &&
          !e.timed_out) {
        e.timed_out = true;
        e.cancel->store(true);
      }
      if (is_final(r.state) && r.finished > 0 && now - r.finished > config_.result_ttl_s) expired.push_back(id);
    }
    for (const auto& id : expired) {
      if (!jobs_[id].record.idempotency_key.empty()) idempotency_.erase(jobs_[id].record.idempotency_key);
      jobs_.erase(id);
      store_.remove(id);
    }
  }
}

}  // namespace aiw
