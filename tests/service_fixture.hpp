// Real parts for the service tests, started and stopped by the tests: `aiw serve` / `aiw worker`
// processes on ephemeral loopback ports (the port comes back through --port-file) and a redis-server
// in a temporary folder on a free loopback port (a missing redis-server fails the test: scripts/setup.sh
// installs it). Plus an HTTP client and the CLI's own output for byte comparisons.
#pragma once
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "service/redis_client.hpp"
#include "test_util.hpp"

namespace aiw::test {

// lavapipe for the processes the tests start, as gpu_test_context does for the test binary.
inline void select_lavapipe() {
  ::signal(SIGPIPE, SIG_IGN);  // a server that stops reading an upload closes the socket under the client
  const char* lvp = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";
  if (!std::getenv("VK_DRIVER_FILES") && !std::getenv("VK_ICD_FILENAMES") && fs::exists(lvp)) {
    ::setenv("VK_DRIVER_FILES", lvp, 1);
    ::setenv("VK_ICD_FILENAMES", lvp, 1);
  }
}

// A child process with stdout and stderr in `log`; it gets SIGTERM if the test binary dies first.
class Child {
 public:
  Child() = default;
  Child(const std::vector<std::string>& argv, const fs::path& log) : log_(log) {
    select_lavapipe();
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("cannot start " + argv[0]);
    if (pid_ == 0) {  // the child: stdout and stderr to the log; SIGTERM when the test binary dies
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) ::dup2(fd, 1), ::dup2(fd, 2), ::close(fd);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(); }

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      pid_ = -1;
      return false;
    }
    return true;
  }
  // SIGTERM (or `sig`), then wait; returns the exit code (-1: killed by a signal).
  int stop(int sig = SIGTERM) {
    if (pid_ <= 0) return exit_code_;
    ::kill(pid_, sig);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return exit_code_;
  }
  int wait_exit() {
    if (pid_ <= 0) return exit_code_;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return exit_code_;
  }
  std::string log() const {
    try {
      return read_file(log_);
    } catch (const std::exception&) {
      return "";
    }
  }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  fs::path log_;
};

inline int free_loopback_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

// `aiw serve` on 127.0.0.1, any free port, store in `store` (extra arguments after).
class Server {
 public:
  Server(const fs::path& dir, const std::vector<std::string>& extra, const std::string& tag = "serve") {
    const fs::path port_file = dir / (tag + ".port");
    fs::remove(port_file);
    std::vector<std::string> argv = {AIW_EXE, "serve", "--listen", "127.0.0.1:0", "--port-file", port_file.string()};
    bool has_store = false;
    for (const auto& e : extra) has_store |= e == "--store" || e == "--redis";
    if (!has_store) argv.insert(argv.end(), {"--store", (dir / "store").string()});
    argv.insert(argv.end(), extra.begin(), extra.end());
    child_ = std::make_unique<Child>(argv, dir / (tag + ".log"));
    const auto t0 = std::chrono::steady_clock::now();
    while (!fs::exists(port_file)) {
      if (!child_->running()) FAIL("aiw serve exited before listening:\n" << child_->log());
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(60))
        FAIL("aiw serve did not start:\n" << child_->log());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    port_ = std::stoi(read_file(port_file));
  }
  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  Child& process() { return *child_; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }

 private:
  std::unique_ptr<Child> child_;
  int port_ = 0;
};

// redis-server on a free loopback port, its data in `dir`, nothing saved.
class RedisServer {
 public:
  explicit RedisServer(const fs::path& dir) {
    REQUIRE(have_program("redis-server"));  // scripts/setup.sh installs it; these tests need the real one
    for (int attempt = 0; attempt < 5; ++attempt) {
      port_ = free_loopback_port();
      const std::string path = run_command("command -v redis-server").output;
      child_ = std::make_unique<Child>(
          std::vector<std::string>{path.substr(0, path.find('\n')), "--port", std::to_string(port_), "--bind",
                                   "127.0.0.1", "--dir", dir.string(), "--save", "", "--appendonly", "no",
                                   "--daemonize", "no"},
          dir / "redis.log");
      const auto t0 = std::chrono::steady_clock::now();
      while (child_->running() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
        try {
          RedisConnection c(address(), 1.0);
          if (c.command({"PING"}).str == "PONG") return;
        } catch (const std::exception&) {}
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      child_.reset();
    }
    FAIL("redis-server did not start");
  }
  std::string url() const { return "redis://127.0.0.1:" + std::to_string(port_) + "/0"; }
  RedisAddress address() const { return parse_redis_url(url()); }

 private:
  std::unique_ptr<Child> child_;
  int port_ = 0;
};

// `aiw worker --redis URL` with `extra` arguments.
inline std::unique_ptr<Child> start_worker(const RedisServer& redis, const fs::path& dir, const std::string& name,
                                           const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {AIW_EXE, "worker", "--redis", redis.url(), "--name", name};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<Child>(argv, dir / (name + ".log"));
}

// Sends `request` as it is on a fresh connection and returns the first response that comes back
// (headers and Content-Length bytes of body), or what arrived before the server closed (or 10 s passed).
inline std::string raw_http(int port, const std::string& request) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(uint16_t(port));
  if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    return "";
  }
  timeval tv{10, 0};
  ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::send(s, request.data(), request.size(), MSG_NOSIGNAL);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(s, buf, sizeof buf, 0)) > 0;) {
    out.append(buf, size_t(n));
    const size_t head = out.find("\r\n\r\n");
    const size_t cl = out.find("Content-Length: ");
    if (head != std::string::npos && cl != std::string::npos && cl < head &&
        out.size() >= head + 4 + std::stoul(out.substr(cl + 16)))
      break;
  }
  ::close(s);
  return out;
}

inline const std::string kSimple = "khronos-RiggedSimple/RiggedSimple.glb";
inline const std::string kFigure = "khronos-RiggedFigure/RiggedFigure.glb";
inline const std::string kCesium = "khronos-CesiumMan/CesiumMan.glb";
inline const std::string kFox = "khronos-Fox/Fox.glb";

inline std::string bundled(const std::string& relative) { return data_path("rigged/" + relative).string(); }

// What `aiw bind MODEL -o X.glb ARGS` writes (computed once per model and arguments).
inline std::string cli_result(const std::string& model, const std::string& args) {
  static std::mutex mutex;
  static std::map<std::string, std::string> cache;
  static TempDir dir("aiw-cli-ref");
  std::lock_guard<std::mutex> lock(mutex);
  const std::string key = model + " " + args;
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const fs::path out = dir / ("ref-" + std::to_string(cache.size()) + ".glb");
  const CommandResult r = run_aiw("bind " + shell_quote(bundled(model)) + " -o " + out.string() + " -q " + args);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  return cache[key] = read_file(out);
}

inline nlohmann::json json_of(const httplib::Result& r) {
  REQUIRE(r);
  INFO(r->body);
  return nlohmann::json::parse(r->body);
}

// The id of an upload's 202 answer (REQUIRE-s the 202).
inline std::string id_of(const httplib::Result& r) {
  REQUIRE(r);
  INFO(r->body);
  REQUIRE(r->status == 202);
  return nlohmann::json::parse(r->body)["id"];
}

// One kind of job of a load test: a bundled model, its query and the same options for aiw bind.
struct LoadCase {
  std::string model, query, cli;
};

struct LoadOutcome {
  std::vector<std::string> results, ids, problems;  // per job: the downloaded .glb, the id, what went wrong
};

// `clients` threads each upload `per_client` jobs (job j is cases[j % size]) to port upload_port(c),
// follow them on status_port(c) and download the results. No Catch assertion runs in the threads.
inline LoadOutcome run_clients(int clients, int per_client, const std::vector<LoadCase>& cases,
                               const std::function<int(int)>& upload_port, const std::function<int(int)>& status_port) {
  const size_t n = size_t(clients * per_client);
  LoadOutcome out{std::vector<std::string>(n), std::vector<std::string>(n), std::vector<std::string>(n)};
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c)
    threads.emplace_back([&, c] {
      httplib::Client up("127.0.0.1", upload_port(c)), down("127.0.0.1", status_port(c));
      up.set_read_timeout(120, 0);
      down.set_read_timeout(120, 0);
      for (int k = 0; k < per_client; ++k) {
        const size_t job = size_t(c * per_client + k);
        const LoadCase& cs = cases[job % cases.size()];
        const auto r = up.Post(("/v1/binds?" + cs.query).c_str(), read_file(bundled(cs.model)), "model/gltf-binary");
        if (!r || r->status != 202) {
          out.problems[job] = r ? r->body : "no answer";
          continue;
        }
        out.ids[job] = nlohmann::json::parse(r->body)["id"];
        for (int polls = 0; polls < 4800; ++polls) {
          const auto s = down.Get(("/v1/binds/" + out.ids[job]).c_str());
          if (!s || s->status != 200) {
            out.problems[job] = s ? s->body : "no answer to a status poll";
            break;
          }
          const std::string st = nlohmann::json::parse(s->body)["status"];
          if (st == "failed" || st == "cancelled") {
            out.problems[job] = s->body;
            break;
          }
          if (st == "done") {
            const auto g = down.Get(("/v1/binds/" + out.ids[job] + "/result").c_str());
            if (g && g->status == 200) out.results[job] = g->body;
            break;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      }
    });
  for (auto& t : threads) t.join();
  return out;
}

// Uploads a bundled model's bytes; returns the answer.
inline httplib::Result post_model(httplib::Client& c, const std::string& model, const std::string& query,
                                  const std::string& type = "model/gltf-binary") {
  return c.Post(("/v1/binds" + (query.empty() ? "" : "?" + query)).c_str(), read_file(bundled(model)), type.c_str());
}

// Polls until the job is final (or `seconds` pass); returns its last status.
inline nlohmann::json wait_final(httplib::Client& c, const std::string& id, double seconds = 120) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const auto r = c.Get(("/v1/binds/" + id).c_str());
    REQUIRE(r);
    REQUIRE(r->status == 200);
    const nlohmann::json j = nlohmann::json::parse(r->body);
    const std::string s = j["status"];
    if (s == "done" || s == "failed" || s == "cancelled") return j;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(seconds))
      FAIL("job " << id << " not final after " << seconds << " s: " << j.dump());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace aiw::test
