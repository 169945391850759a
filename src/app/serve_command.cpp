// `aiw serve`: the skinning-weight service (docs/service.md). Embedded (a store folder, worker threads
// here) or, with --redis, an API node of a Redis-backed cluster (and, with --jobs N, N workers too).
#include <signal.h>

#include <httplib.h>

#include <cstdio>
#include <memory>
#include <thread>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "pipeline/bind_job.hpp"
#include "service/auth.hpp"
#include "service/http_api.hpp"
#include "service/local_backend.hpp"
#include "service/redis_backend.hpp"
#include "service/static_files.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

void add_worker_options(CLI::App* c, ServeCommand& cmd) {
  c->add_option("--redis", cmd.redis, "the shared queue: redis://HOST:PORT/DB (Redis 7)");
  c->add_option("--device", cmd.device, "where binds run: auto (a Vulkan device when there is one), gpu, or cpu")
      ->default_val("auto")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}));
  c->add_option("--max-resolution", cmd.max_resolution, "largest --resolution a job may ask for")
      ->default_val(1024)
      ->check(CLI::Range(8, 2048));
  c->add_option("--job-timeout", cmd.job_timeout,
                "seconds a bind may run before it is stopped and failed (0: no limit)")
      ->default_val(600)
      ->check(CLI::Range(0.0, 1e7));
  c->add_option("--result-ttl", cmd.result_ttl, "seconds a finished job and its files are kept")
      ->default_val(86400)
      ->check(CLI::Range(1.0, 1e9));
  c->add_option("--threads", cmd.threads, "CPU threads per bind (0: all cores)")
      ->default_val(0)
      ->check(CLI::Range(0, 1024));
  c->add_option("--visibility-timeout", cmd.visibility_timeout,
                "Redis mode: seconds without a heartbeat before another worker takes a job over")
      ->default_val(60)
      ->check(CLI::Range(1.0, 86400.0));
  c->add_option("--max-upload-mib", cmd.max_upload_mib, "largest upload (glTF plus anatomy), MiB")
      ->default_val(256)
      ->check(CLI::Range(1, 4095));
  c->add_option("--max-result-mib", cmd.max_result_mib,
                "Redis mode: largest result (glb plus preview) kept in Redis, MiB")
      ->default_val(512)
      ->check(CLI::Range(1, 4095));
  c->add_flag("-q,--quiet", cmd.quiet, "print nothing but errors");
}

void add_serve_command(CLI::App& app, ServeCommand& cmd) {
  CLI::App* c = app.add_subcommand("serve", "run the skinning-weight service (HTTP API, job queue, workers)");
  c->add_option("--listen", cmd.listen, "HOST:PORT to listen on (port 0: any free port)")
      ->default_val("127.0.0.1:8080");
  c->add_option("--store", cmd.store, "folder of the embedded server's jobs (inputs, results, status)")
      ->default_val("aiw-store");
  c->add_option("--jobs", cmd.jobs,
                "binds at a time (embedded: default 1; with --redis: workers in this process, default 0)")
      ->check(CLI::Range(0, 64));
  c->add_option("--max-queue", cmd.max_queue, "jobs waiting at most; more are refused with 429")
      ->default_val(64)
      ->check(CLI::Range(1, 100000));
  c->add_option("--token-file", cmd.token_file, "bearer tokens, one per line (required off loopback)");
  c->add_option("--web-root", cmd.web_root, "folder of the web page served at / (default: the source tree's web/)");
  c->add_option("--port-file", cmd.port_file, "write the port listened on to this file once listening");
  c->add_option("--upload-timeout", cmd.upload_timeout, "seconds an upload may take to arrive")
      ->default_val(600)
      ->check(CLI::Range(1.0, 86400.0));
  add_worker_options(c, cmd);
}

void add_worker_command(CLI::App& app, ServeCommand& cmd) {
  CLI::App* c = app.add_subcommand("worker", "bind jobs from a Redis queue shared with `aiw serve --redis` nodes");
  c->add_option("--jobs", cmd.jobs, "binds at a time (each with its own device context)")
      ->default_val(1)
      ->check(CLI::Range(1, 64));
  c->add_option("--name", cmd.worker_name,
                "this worker's consumer name (default: host and process id); a "
                "restarted worker with the same name first re-runs its own unfinished jobs");
  add_worker_options(c, cmd);
  c->get_option("--redis")->required();
}

namespace {

struct Listen {
  std::string host;
  int port = 0;
};

Listen parse_listen(const std::string& text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    fail(ErrorKind::Usage, "--listen " + text + ": write HOST:PORT, e.g. 127.0.0.1:8080");
  Listen l;
  l.host = text.substr(0, colon);
  if (l.host.size() > 2 && l.host.front() == '[' && l.host.back() == ']') l.host = l.host.substr(1, l.host.size() - 2);
  const std::string port = text.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) > 65535)
    fail(ErrorKind::Usage, "--listen " + text + ": the port must be 0..65535");
  l.port = std::stoi(port);
  return l;
}

// SIGINT/SIGTERM end the server cleanly (a thread waits for them, so they are blocked everywhere else);
// SIGPIPE from a client that went away is ignored.
sigset_t block_stop_signals() {
  ::signal(SIGPIPE, SIG_IGN);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

void log_line(const ServeCommand& cmd, const std::string& line) {
  if (!cmd.quiet) std::fprintf(stderr, "aiw %s: %s\n", cmd.worker_mode ? "worker" : "serve", line.c_str());
}

}  // namespace

std::vector<std::unique_ptr<VulkanContext>> open_worker_devices(const ServeCommand& cmd, int n) {
  std::vector<std::unique_ptr<VulkanContext>> devices;
  for (int i = 0; i < n; ++i) {
    std::string note;
    devices.push_back(open_bind_device(cmd.device, note));
    if (i == 0 && !note.empty())
      log_line(cmd, note + (n > 1 ? " (one context per worker, " + std::to_string(n) + ")" : ""));
    if (!devices.back()) {  // CPU path: no more device work to open
      for (int k = i + 1; k < n; ++k) devices.push_back(nullptr);
      break;
    }
  }
  return devices;
}

// Fails now, naming the address, when Redis is not there (a usage error: the --redis given is wrong or down).
void check_redis(const RedisAddress& address) {
  try {
    RedisConnection probe(address);
    ensure_redis_queue(probe);
  } catch (const RedisError& e) {
    fail(ErrorKind::Usage, std::string(e.what()) + "; check --redis and that redis-server (7.x) runs there");
  }
}

RedisConfig redis_config(const ServeCommand& cmd, const std::vector<VulkanContext*>& devices, Metrics* metrics) {
  RedisConfig rc;
  rc.address = parse_redis_url(cmd.redis);
  rc.devices = devices;
  rc.worker_name = cmd.worker_name;
  rc.max_queue = cmd.max_queue;
  rc.job_timeout_s = cmd.job_timeout;
  rc.result_ttl_s = cmd.result_ttl;
  rc.visibility_timeout_s = cmd.visibility_timeout;
  rc.max_result_bytes = uint64_t(cmd.max_result_mib) << 20;
  rc.threads = cmd.threads;
  rc.metrics = metrics;
  rc.quiet = cmd.quiet;
  return rc;
}

int run_worker(ServeCommand cmd) {
  cmd.worker_mode = true;
  const sigset_t stop_signals = block_stop_signals();
  check_redis(parse_redis_url(cmd.redis));
  std::vector<std::unique_ptr<VulkanContext>> devices = open_worker_devices(cmd, cmd.jobs);
  std::vector<VulkanContext*> device_ptrs;
  for (const auto& d : devices) device_ptrs.push_back(d.get());
  RedisConfig rc = redis_config(cmd, device_ptrs, nullptr);
  log_line(cmd, "taking jobs from " + cmd.redis + " with " + std::to_string(cmd.jobs) + " worker" +
                    (cmd.jobs == 1 ? "" : "s"));
  RedisWorkers workers(rc);
  int sig = 0;
  sigwait(&stop_signals, &sig);
  log_line(cmd, "stopping");
  workers.stop();
  return 0;
}

int run_serve(ServeCommand cmd) {
  const sigset_t stop_signals = block_stop_signals();
  const Listen listen = parse_listen(cmd.listen);
  ApiConfig api;
  if (!cmd.token_file.empty()) api.tokens = load_tokens(cmd.token_file);
  if (!is_loopback_host(listen.host) && api.tokens.empty())
    fail(ErrorKind::Usage, "--listen " + cmd.listen + " is not a loopback address: anyone who can reach it could " +
                               "submit jobs; give --token-file FILE (bearer tokens, one per line)");
  const int jobs = cmd.jobs >= 0 ? cmd.jobs : (cmd.redis.empty() ? 1 : 0);
  api.max_upload_bytes = uint64_t(cmd.max_upload_mib) << 20;
  api.max_resolution = cmd.max_resolution;
  api.web_root = default_web_root(cmd.web_root);
  api.upload_timeout_s = cmd.upload_timeout;
  Metrics metrics;
  std::vector<std::unique_ptr<VulkanContext>> devices = open_worker_devices(cmd, jobs);
  std::vector<VulkanContext*> device_ptrs;
  for (const auto& d : devices) device_ptrs.push_back(d.get());

  std::unique_ptr<JobBackend> backend;
  if (cmd.redis.empty()) {
    if (jobs == 0) fail(ErrorKind::Usage, "--jobs 0 without --redis: nothing would run the jobs");
    LocalConfig lc;
    lc.store_dir = cmd.store;
    lc.devices = device_ptrs;
    lc.max_queue = cmd.max_queue;
    lc.job_timeout_s = cmd.job_timeout;
    lc.result_ttl_s = cmd.result_ttl;
    lc.threads = cmd.threads;
    lc.max_resolution = cmd.max_resolution;
    lc.metrics = &metrics;
    lc.quiet = cmd.quiet;
    backend = std::make_unique<LocalBackend>(lc);
  } else {
    const RedisConfig rc = redis_config(cmd, device_ptrs, &metrics);
    check_redis(rc.address);
    backend = std::make_unique<RedisBackend>(rc);
  }

  httplib::Server server;
  install_api(server, *backend, metrics, api);
  const int port = listen.port == 0                                ? server.bind_to_any_port(listen.host)
                   : server.bind_to_port(listen.host, listen.port) ? listen.port
                                                                   : -1;
  if (port <= 0)
    fail(ErrorKind::Usage,
         "--listen " + cmd.listen + ": cannot listen there (in use, or not an address of this machine)");
  log_line(cmd, "listening on http://" +
                    (listen.host.find(':') != std::string::npos ? "[" + listen.host + "]" : listen.host) + ":" +
                    std::to_string(port) + " (" + (cmd.redis.empty() ? "store " + cmd.store : "redis " + cmd.redis) +
                    ", " + std::to_string(jobs) + " worker" + (jobs == 1 ? "" : "s") +
                    (api.web_root.empty() ? ", no web page" : ", page " + api.web_root) + ")");
  if (!cmd.port_file.empty()) write_file_atomically(cmd.port_file, std::to_string(port) + "\n");

  std::thread stopper([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    if (sig != 0) log_line(cmd, std::string("stopping (") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + ")");
    server.stop();
  });
  server.listen_after_bind();
  server.stop();
  ::kill(::getpid(), SIGTERM);  // ends the stopper if listening ended for another reason (blocked: goes to sigwait)
  stopper.join();
  backend.reset();  // running binds stop and stay queued for the next start
  log_line(cmd, "stopped");
  return 0;
}

}  // namespace aiw
