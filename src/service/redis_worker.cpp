// The workers of the Redis mode (see redis_backend.hpp): take, bind with heartbeats, store, acknowledge.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>

#include "core/error.hpp"
#include "service/job_id.hpp"
#include "service/job_runner.hpp"
#include "service/redis_backend.hpp"
#include "service/redis_keys.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

namespace keys = redis_keys;

namespace {

// Marks a queued (or reclaimed) job running on this worker; 0 when it is no longer to be run.
const char* kTakeScript = R"(
local s = redis.call('HGET', KEYS[1], 'state')
if s == 'queued' or s == 'running' then
  redis.call('HSET', KEYS[1], 'state', 'running', 'worker', ARGV[1], 'started', ARGV[2], 'heartbeat', ARGV[2],
             'stage', 'starting', 'fraction', '0', 'cancel', '0')
  redis.call('HINCRBY', KEYS[1], 'attempts', 1)
  redis.call('ZREM', KEYS[2], ARGV[3])
  return 1
end
return 0
)";

struct Entry {
  std::string stream_id, job_id;
};

// The entries of an XREADGROUP / XAUTOCLAIM entry list [[id, [field, value, ...]], ...].
std::vector<Entry> entries_of(const RedisValue& list) {
  std::vector<Entry> out;
  if (list.type != RedisValue::Array) return out;
  for (const RedisValue& e : list.elements) {
    if (e.type != RedisValue::Array || e.elements.size() < 2) continue;
    Entry en{e.elements[0].str, ""};
    const RedisValue& f = e.elements[1];
    for (size_t i = 0; f.type == RedisValue::Array && i + 1 < f.elements.size(); i += 2)
      if (f.elements[i].str == "id") en.job_id = f.elements[i + 1].str;
    out.push_back(en);
  }
  return out;
}

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "worker";
  return buf;
}

std::string ttl(double s) { return std::to_string(std::max<int64_t>(1, int64_t(s))); }

// What the bind reports, for the heartbeat to publish.
struct Shared {
  std::mutex mutex;
  std::condition_variable wake;
  std::string stage = "starting";
  double fraction = 0;
  bool done = false;
};

// Where a bind that did not finish stopped: the stage and its fraction, kept in the job's record.
struct StoppedAt {
  std::string stage;
  double fraction = 0;
};

class Worker {
 public:
  Worker(const RedisConfig& c, std::string name, VulkanContext* gpu, std::atomic<bool>& stopping,
         std::atomic<int>& running)
      : config(c), name(std::move(name)), gpu(gpu), stopping(stopping), running(running), redis(c.address) {
    redis.set_timeout(std::max(5.0, c.visibility_timeout_s));
    ensure_redis_queue(redis);
  }

  void run() {
    // A restarted worker with the same name first finishes what it had taken.
    for (const Entry& e : entries_of(read_group("0")))
      if (!stopping) handle(e);
    while (!stopping) {
      try {
        const RedisValue claimed =
            redis.command({"XAUTOCLAIM", keys::kQueue, keys::kGroup, name,
                           std::to_string(int64_t(config.visibility_timeout_s * 1000)), "0-0", "COUNT", "1"});
        const std::vector<Entry> taken = entries_of(claimed[1]);
        if (!taken.empty()) {
          log("took over job " + taken[0].job_id + " (its worker stopped sending heartbeats)");
          handle(taken[0]);
          continue;
        }
        for (const Entry& e : entries_of(read_group(">"))) handle(e);
      } catch (const RedisError& e) {
        log(e.what());
        std::this_thread::sleep_for(std::chrono::seconds(1));
      }
    }
  }

 private:
  const RedisConfig& config;
  std::string name;
  VulkanContext* gpu;
  std::atomic<bool>& stopping;
  std::atomic<int>& running;
  RedisConnection redis;

  void log(const std::string& line) const {
    if (!config.quiet) std::fprintf(stderr, "aiw worker %s: %s\n", name.c_str(), line.c_str());
  }

  RedisValue read_group(const std::string& from) {
    std::vector<std::string> args = {"XREADGROUP", "GROUP", keys::kGroup, name, "COUNT", "1"};
    if (from == ">") args.insert(args.end(), {"BLOCK", "1000"});
    args.insert(args.end(), {"STREAMS", keys::kQueue, from});
    const RedisValue v = redis.command(args);
    if (v.type != RedisValue::Array || v.elements.empty()) return {};
    return v[0][1];
  }

  void ack(const Entry& e) {
    redis.command({"XACK", keys::kQueue, keys::kGroup, e.stream_id});
    redis.command({"XDEL", keys::kQueue, e.stream_id});
  }

  long long deliveries(const Entry& e) {
    const RedisValue p = redis.command({"XPENDING", keys::kQueue, keys::kGroup, e.stream_id, e.stream_id, "1"});
    if (p.type != RedisValue::Array || p.elements.empty()) return 1;
    return p[0][3].integer;
  }

  void handle(const Entry& e) {
    if (!is_job_id(e.job_id)) return ack(e);
    const long long n = deliveries(e);
    if (n > config.max_attempts) {
      log("job " + e.job_id + " was delivered " + std::to_string(n) + " times: failing it");
      finish(e, BindJobResult{},
             JobFailure{"worker_lost",
                        "the job stopped " + std::to_string(n - 1) +
                            " workers (killed, crashed or lost while binding it); it is not run again",
                        int(ErrorKind::Internal)},
             "failed");
      return;
    }
    const RedisValue took = redis.command(
        {"EVAL", kTakeScript, "2", keys::job(e.job_id), keys::kQueued, name, std::to_string(unix_now()), e.job_id});
    if (took.integer != 1) return ack(e);  // cancelled, finished or expired meanwhile
    struct Busy {
      std::atomic<int>& n;
      explicit Busy(std::atomic<int>& c) : n(c) { ++n; }
      ~Busy() { --n; }
    } busy(running);
    bind(e);
  }

  void bind(const Entry& e) {
    const std::string id = e.job_id;
    std::atomic<bool> cancel{false};
    bool timed_out = false;
    Shared shared;
    std::thread heartbeat([&] { beat(e, shared, cancel, timed_out); });
    BindJobResult result;
    try {
      const auto rec = record_from_hash(redis.command({"HGETALL", keys::job(id)}));
      const RedisValue input = redis.command({"GET", keys::input(id)});
      if (!rec || input.is_nil()) fail(ErrorKind::Internal, "the job's record or input is missing from Redis");
      std::optional<AnatomyFiles> anatomy;
      if (rec->anatomy) {
        const RedisValue h = redis.command({"HGETALL", keys::anatomy(id)});
        AnatomyFiles f;
        for (size_t i = 0; i + 1 < h.elements.size(); i += 2) {
          const std::string& k = h.elements[i].str;
          if (k == "manifest") f.manifest = h.elements[i + 1].str;
          if (k.rfind("mesh:", 0) == 0) f.meshes[k.substr(5)] = h.elements[i + 1].str;
        }
        anatomy = std::move(f);
      }
      const JobOptions options = job_options_from_json(rec->options, 2048);
      Progress progress(false);
      progress.set_cancel_flag(&cancel);
      progress.set_stop_flag(&stopping);
      progress.set_sink([&shared](const std::string& stage, double fraction) {
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.stage = stage;
        shared.fraction = fraction;
      });
      if (gpu) gpu->reset_peak_allocated();
      result = run_service_job(options, input.str, anatomy, gpu, config.threads, progress);
    } catch (const RedisError&) {
      stop_heartbeat(shared, heartbeat);
      throw;  // the entry stays pending: this worker or another takes it again
    } catch (const Error& ex) {
      result.error = BindJobError{ex.kind(), ex.what(), false};
    } catch (const std::exception& ex) {
      result.error = BindJobError{ErrorKind::Internal, ex.what(), true};
    }
    stop_heartbeat(shared, heartbeat);
    const StoppedAt at{shared.stage, shared.fraction};
    const bool cancelled = result.error && result.error->kind == ErrorKind::Cancelled;
    if (cancelled && stopping && !timed_out) return requeue(e);
    if (cancelled && timed_out)
      return finish(e, result,
                    JobFailure{"timeout",
                               "the bind ran longer than the worker's job timeout (" +
                                   std::to_string(int(config.job_timeout_s)) + " s); lower the resolution",
                               int(ErrorKind::Cancelled)},
                    "failed", at);
    if (cancelled) return finish(e, result, std::nullopt, "cancelled", at);
    if (result.error)
      return finish(
          e, result,
          failure_of(result.error->kind, (result.error->unexpected ? "internal error: " : "") + result.error->message),
          "failed", at);
    if (result.glb.size() + result.preview_png.size() > config.max_result_bytes)
      return finish(e, result,
                    JobFailure{"output",
                               "the result (" + std::to_string(result.glb.size() >> 20) +
                                   " MiB) is larger than the queue's result cap of " +
                                   std::to_string(config.max_result_bytes >> 20) + " MiB",
                               int(ErrorKind::Output)},
                    "failed");
    finish(e, result, std::nullopt, "done");
  }

  void stop_heartbeat(Shared& shared, std::thread& t) {
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      shared.done = true;
    }
    shared.wake.notify_all();
    t.join();
  }

  // While the bind runs: refresh the claim (XCLAIM JUSTID keeps the delivery count), publish the
  // stage, pick up a cancel request, enforce the job timeout, and stop on shutdown.
  void beat(const Entry& e, Shared& shared, std::atomic<bool>& cancel, bool& timed_out) {
    const double interval = std::clamp(config.visibility_timeout_s / 4, 0.1, 0.5);
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<RedisConnection> hb;
    std::unique_lock<std::mutex> lock(shared.mutex);
    while (!shared.done) {
      shared.wake.wait_for(lock, std::chrono::duration<double>(interval));
      if (shared.done) break;
      const std::string stage = shared.stage, fraction = std::to_string(shared.fraction);
      lock.unlock();
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (config.job_timeout_s > 0 && elapsed > config.job_timeout_s && !cancel) timed_out = true, cancel = true;
      if (stopping) cancel = true;
      try {
        if (!hb) hb = std::make_unique<RedisConnection>(config.address);
        hb->command({"XCLAIM", keys::kQueue, keys::kGroup, name, "0", e.stream_id, "JUSTID"});
        hb->command({"HSET", keys::job(e.job_id), "heartbeat", std::to_string(unix_now()), "stage", stage, "fraction",
                     fraction});
        if (hb->command({"HGET", keys::job(e.job_id), "cancel"}).str == "1") cancel = true;
      } catch (const RedisError& ex) {
        hb.reset();
        log(std::string("heartbeat: ") + ex.what());
      }
      lock.lock();
    }
  }

  // A bind stopped by this worker's shutdown: queue the job again under a fresh entry (delivery count 1).
  void requeue(const Entry& e) {
    const auto rec = record_from_hash(redis.command({"HGETALL", keys::job(e.job_id)}));
    redis.command({"HSET", keys::job(e.job_id), "state", "queued", "stage", "", "fraction", "0"});
    redis.command({"HINCRBY", keys::job(e.job_id), "attempts", "-1"});
    redis.command({"ZADD", keys::kQueued, std::to_string(rec ? rec->seq : 0), e.job_id});
    redis.command({"XADD", keys::kQueue, "*", "id", e.job_id});
    ack(e);
    log("stopping: job " + e.job_id + " queued again");
  }

  // Outputs first (with the TTL), then the final state, then the acknowledgement. A job that did not
  // finish keeps the stage and fraction it stopped at.
  void finish(const Entry& e, const BindJobResult& result, const std::optional<JobFailure>& failure,
              const std::string& state, const StoppedAt& at = {}) {
    const std::string id = e.job_id, t = ttl(config.result_ttl_s);
    nlohmann::json outcome = {{"warnings", result.warnings},
                              {"bind_seconds", result.seconds},
                              {"result_bytes", state == "done" ? result.glb.size() : 0},
                              {"has_preview", state == "done" && !result.preview_png.empty()}};
    if (failure)
      outcome["error"] = {{"code", failure->code}, {"message", failure->message}, {"exit_code", failure->exit_code}};
    if (state == "done") {
      redis.command({"SET", keys::output(id, Artifact::Result), result.glb, "EX", t});
      redis.command({"SET", keys::output(id, Artifact::Report), result.report.dump(2) + "\n", "EX", t});
      if (!result.preview_png.empty())
        redis.command({"SET", keys::output(id, Artifact::Preview), result.preview_png, "EX", t});
    }
    redis.command({"HSET", keys::job(id), "state", state, "finished", std::to_string(unix_now()), "outcome",
                   outcome.dump(), "stage", state == "done" ? "" : at.stage, "fraction",
                   state == "done" ? "1" : std::to_string(at.fraction)});
    redis.command({"HINCRBY", keys::job(id), "completions", "1"});
    redis.command({"EXPIRE", keys::job(id), t});
    if (state == "done") {  // the upload stays as long as its result: the web page shows and compares both
      redis.command({"EXPIRE", keys::input(id), t});
      redis.command({"DEL", keys::anatomy(id)});
    } else {
      redis.command({"DEL", keys::input(id), keys::anatomy(id)});
    }
    redis.command({"ZREM", keys::kQueued, id});
    ack(e);
    if (config.metrics) config.metrics->job_finished(state, result.seconds > 0 ? result.seconds : -1);
    log("job " + id + " " + state + (failure ? ": " + failure->message : "") +
        (result.seconds > 0 ? " (" + std::to_string(int(result.seconds * 1000)) + " ms)" : ""));
  }
};

}  // namespace

RedisWorkers::RedisWorkers(const RedisConfig& config) : config_(config) {
  if (config_.worker_name.empty()) config_.worker_name = host_name() + "-" + std::to_string(::getpid());
  for (size_t i = 0; i < config_.devices.size(); ++i) threads_.emplace_back([this, i] { loop(i); });
}

RedisWorkers::~RedisWorkers() { stop(); }

void RedisWorkers::stop() {
  stopping_ = true;
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

void RedisWorkers::loop(size_t index) {
  const std::string name = config_.worker_name + (config_.devices.size() > 1 ? "-" + std::to_string(index) : "");
  while (!stopping_) {
    try {
      Worker w(config_, name, config_.devices[index], stopping_, running_);
      w.run();
    } catch (const std::exception& e) {
      if (!config_.quiet) std::fprintf(stderr, "aiw worker %s: %s; retrying in 1 s\n", name.c_str(), e.what());
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
}

}  // namespace aiw
