#include "service/redis_backend.hpp"

#include <map>

#include "core/error.hpp"
#include "service/job_id.hpp"
#include "service/redis_keys.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

namespace keys = redis_keys;

namespace {

// Cancels atomically: a queued job becomes cancelled (1), a running one is asked to stop (2), a
// final one is left (0), a missing one is -1.
const char* kCancelScript = R"(
local s = redis.call('HGET', KEYS[1], 'state')
if not s then return -1 end
if s == 'queued' then
  redis.call('HSET', KEYS[1], 'state', 'cancelled', 'finished', ARGV[1], 'stage', '')
  redis.call('ZREM', KEYS[2], ARGV[2])
  redis.call('EXPIRE', KEYS[1], ARGV[3])
  redis.call('DEL', KEYS[3], KEYS[4])
  return 1
elseif s == 'running' then
  redis.call('HSET', KEYS[1], 'cancel', '1')
  return 2
end
return 0
)";

double number(const std::map<std::string, std::string>& f, const std::string& key) {
  const auto it = f.find(key);
  if (it == f.end() || it->second.empty()) return 0;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

void ensure_redis_queue(RedisConnection& redis) {
  try {
    redis.command({"XGROUP", "CREATE", keys::kQueue, keys::kGroup, "0", "MKSTREAM"});
  } catch (const RedisError& e) {
    if (std::string(e.what()).find("BUSYGROUP") == std::string::npos) throw;
  }
}

std::optional<JobRecord> record_from_hash(const RedisValue& h) {
  if (h.type != RedisValue::Array || h.elements.empty()) return std::nullopt;
  std::map<std::string, std::string> f;
  for (size_t i = 0; i + 1 < h.elements.size(); i += 2) f[h.elements[i].str] = h.elements[i + 1].str;
  try {
    nlohmann::json j = nlohmann::json::parse(f.at("record"));
    j["status"] = f.at("state");
    JobRecord r = JobRecord::from_json(j);
    r.worker = f.count("worker") ? f["worker"] : "";
    r.started = number(f, "started");
    r.finished = number(f, "finished");
    r.stage = f.count("stage") ? f["stage"] : "";
    r.fraction = number(f, "fraction");
    r.attempts = int(number(f, "attempts"));
    if (f.count("outcome")) {
      const nlohmann::json o = nlohmann::json::parse(f["outcome"]);
      r.warnings = o.value("warnings", std::vector<std::string>{});
      r.bind_seconds = o.value("bind_seconds", 0.0);
      r.result_bytes = o.value("result_bytes", uint64_t(0));
      r.has_preview = o.value("has_preview", false);
      if (o.contains("error"))
        r.failure = JobFailure{o["error"].value("code", "internal"), o["error"].value("message", ""),
                               o["error"].value("exit_code", 70)};
    }
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

RedisBackend::RedisBackend(RedisConfig config) : config_(std::move(config)) {
  auto c = std::make_unique<RedisConnection>(config_.address);
  ensure_redis_queue(*c);
  give(std::move(c));
  if (!config_.devices.empty()) workers_ = std::make_unique<RedisWorkers>(config_);
}

RedisBackend::~RedisBackend() { workers_.reset(); }

std::unique_ptr<RedisConnection> RedisBackend::take() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pool_.empty()) {
      auto c = std::move(pool_.back());
      pool_.pop_back();
      return c;
    }
  }
  return std::make_unique<RedisConnection>(config_.address);
}

void RedisBackend::give(std::unique_ptr<RedisConnection> c) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pool_.size() < 16) pool_.push_back(std::move(c));
}

// Runs f(connection) with a pooled connection; a connection that failed is dropped, not pooled.
template <class F>
auto RedisBackend::with_redis(F&& f) {
  auto c = take();
  try {
    auto result = f(*c);
    give(std::move(c));
    return result;
  } catch (const RedisError&) {
    throw;
  } catch (...) {
    give(std::move(c));
    throw;
  }
}

std::pair<JobView, bool> RedisBackend::submit(Submission s) {
  return with_redis([&](RedisConnection& r) -> std::pair<JobView, bool> {
    if (!s.idempotency_key.empty()) {
      const RedisValue known = r.command({"GET", keys::idempotency(s.idempotency_key)});
      if (!known.is_nil() && is_job_id(known.str)) {
        if (auto v = find(known.str)) return {*v, true};
      }
    }
    const long long depth = r.command({"ZCARD", keys::kQueued}).integer;
    if (depth >= config_.max_queue)
      throw QueueFull("the queue is full (" + std::to_string(depth) + " jobs, --max-queue " +
                          std::to_string(config_.max_queue) + "); retry later",
                      5);
    JobRecord rec;
    rec.id = new_job_id();
    rec.seq = uint64_t(r.command({"INCR", keys::kSeq}).integer);
    rec.created = unix_now();
    rec.options = s.options.to_json();
    rec.anatomy = s.anatomy.has_value();
    rec.input_bytes = s.input.size();
    rec.idempotency_key = s.idempotency_key;
    nlohmann::json record = rec.to_json();
    r.command({"SET", keys::input(rec.id), s.input});
    if (s.anatomy) {
      std::vector<std::string> args = {"HSET", keys::anatomy(rec.id), "manifest", s.anatomy->manifest};
      for (const auto& [name, text] : s.anatomy->meshes) args.push_back("mesh:" + name), args.push_back(text);
      r.command(args);
    }
    r.command({"HSET", keys::job(rec.id), "state", "queued", "record", record.dump(), "attempts", "0"});
    r.command({"ZADD", keys::kQueued, std::to_string(rec.seq), rec.id});
    if (!s.idempotency_key.empty()) {
      const RedisValue set = r.command({"SET", keys::idempotency(s.idempotency_key), rec.id, "NX", "EX",
                                        std::to_string(int64_t(config_.result_ttl_s))});
      if (set.is_nil()) {  // another node took the key a moment ago: that job is the one
        r.command({"DEL", keys::job(rec.id), keys::input(rec.id), keys::anatomy(rec.id)});
        r.command({"ZREM", keys::kQueued, rec.id});
        const std::string other = r.command({"GET", keys::idempotency(s.idempotency_key)}).str;
        if (auto v = find(other)) return {*v, true};
      }
    }
    r.command({"XADD", keys::kQueue, "*", "id", rec.id});
    const RedisValue rank = r.command({"ZRANK", keys::kQueued, rec.id});
    JobView v{rec, rank.is_nil() ? -1 : int(rank.integer)};
    return {v, false};
  });
}

std::optional<JobView> RedisBackend::find(const std::string& id) {
  if (!is_job_id(id)) return std::nullopt;
  return with_redis([&](RedisConnection& r) -> std::optional<JobView> {
    auto rec = record_from_hash(r.command({"HGETALL", keys::job(id)}));
    if (!rec) return std::nullopt;
    int position = -1;
    if (rec->state == JobState::Queued) {
      const RedisValue rank = r.command({"ZRANK", keys::kQueued, id});
      if (!rank.is_nil()) position = int(rank.integer);
    }
    return JobView{*rec, position};
  });
}

std::optional<std::string> RedisBackend::artifact(const std::string& id, Artifact what) {
  if (!is_job_id(id)) return std::nullopt;
  return with_redis([&](RedisConnection& r) -> std::optional<std::string> {
    const RedisValue v = r.command({"GET", keys::output(id, what)});
    if (v.is_nil()) return std::nullopt;
    return v.str;
  });
}

std::optional<JobView> RedisBackend::cancel(const std::string& id) {
  if (!is_job_id(id)) return std::nullopt;
  const long long outcome = with_redis([&](RedisConnection& r) {
    return r
        .command({"EVAL", kCancelScript, "4", keys::job(id), keys::kQueued, keys::input(id), keys::anatomy(id),
                  std::to_string(unix_now()), id, std::to_string(int64_t(config_.result_ttl_s))})
        .integer;
  });
  if (outcome < 0) return std::nullopt;
  if (outcome == 1 && config_.metrics) config_.metrics->job_finished("cancelled", -1);
  return find(id);
}

bool RedisBackend::ready(std::string& why) {
  try {
    const long long depth = with_redis([&](RedisConnection& r) { return r.command({"ZCARD", keys::kQueued}).integer; });
    if (depth >= config_.max_queue) {
      why = "the queue is full (" + std::to_string(depth) + " jobs)";
      return false;
    }
    return true;
  } catch (const RedisError& e) {
    why = e.what();
    return false;
  }
}

MetricsGauges RedisBackend::gauges() {
  MetricsGauges g;
  try {
    g.queue_depth = with_redis([&](RedisConnection& r) { return r.command({"ZCARD", keys::kQueued}).integer; });
  } catch (const RedisError&) {
    g.queue_depth = -1;
  }
  g.jobs_by_state["queued"] = g.queue_depth;
  g.running = workers_ ? workers_->running() : 0;
  g.jobs_by_state["running"] = g.running;  // by this process's workers
  g.workers = int(config_.devices.size());
  for (VulkanContext* d : config_.devices)
    if (d) g.device_memory_bytes += d->allocated_bytes();
  return g;
}

}  // namespace aiw
