// The Redis mode end to end, with a real redis-server started here on a free loopback port: API nodes
// (`aiw serve --redis`) and workers (`aiw worker --redis`) as separate processes. Any API node answers
// for any job; a worker killed mid-bind loses nothing (its entry is taken over after the visibility
// timeout); a job that keeps killing workers fails with the reason; cancel reaches a remote bind.
#include <catch2/catch.hpp>
#include <set>
#include <thread>

#include "service/redis_keys.hpp"
#include "service_fixture.hpp"

using namespace aiw::test;
using nlohmann::json;

namespace {

std::string hget(const RedisServer& redis, const std::string& id, const std::string& field) {
  aiw::RedisConnection c(redis.address());
  return c.command({"HGET", aiw::redis_keys::job(id), field}).str;
}

// Waits until the job runs and its stage contains `stage`; returns its status.
json wait_running(httplib::Client& http, const std::string& id, const std::string& stage) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const json j = json_of(http.Get(("/v1/binds/" + id).c_str()));
    if (j["status"] == "running" && j["stage"].get<std::string>().find(stage) != std::string::npos) return j;
    REQUIRE(j["status"] != "done");
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

TEST_CASE("service (redis): 30 jobs from 10 clients over 2 API nodes and 3 workers, each byte-identical to aiw bind",
          "[service][redis][slow]") {
  TempDir dir("aiw-redis-load");
  RedisServer redis(dir.path());
  Server api1(dir.path(), {"--redis", redis.url(), "-q"}, "api1");
  Server api2(dir.path(), {"--redis", redis.url(), "-q"}, "api2");
  std::vector<std::unique_ptr<Child>> workers;
  for (int w = 0; w < 3; ++w)
    workers.push_back(start_worker(redis, dir.path(), "w" + std::to_string(w), {"--device", "cpu", "-q"}));
  const std::vector<LoadCase> cases = {{kSimple, "resolution=32", "--resolution 32"},
                                       {kFigure, "resolution=40", "--resolution 40"},
                                       {kCesium, "resolution=32", "--resolution 32"},
                                       {kFox, "resolution=32&max-influences=6", "--resolution 32 --max-influences 6"}};
  std::vector<std::string> expected;
  for (const auto& c : cases) expected.push_back(cli_result(c.model, "--device cpu " + c.cli));
  // uploads go to one API node, polls and downloads to the other
  const LoadOutcome out = run_clients(
      10, 3, cases, [&](int c) { return (c % 2 ? api1 : api2).port(); },
      [&](int c) { return (c % 2 ? api2 : api1).port(); });
  std::set<std::string> used_workers;
  for (size_t job = 0; job < 30; ++job) {
    INFO("job " << job << ": " << out.problems[job]);
    CHECK(out.results[job] == expected[job % cases.size()]);
    if (!out.ids[job].empty()) {
      CHECK(hget(redis, out.ids[job], "completions") == "1");
      used_workers.insert(hget(redis, out.ids[job], "worker"));
    }
  }
  CHECK(used_workers.size() == 3);  // the work was shared
  // finished jobs are acknowledged and gone from the stream
  aiw::RedisConnection c(redis.address());
  CHECK(c.command({"XLEN", aiw::redis_keys::kQueue}).integer == 0);
  CHECK(c.command({"ZCARD", aiw::redis_keys::kQueued}).integer == 0);
  CHECK(c.command({"TTL", aiw::redis_keys::output(out.ids[0], aiw::Artifact::Result)}).integer > 0);
}

TEST_CASE("service (redis): SIGKILL a worker mid-bind, and every job still finishes, once", "[service][redis][slow]") {
  TempDir dir("aiw-redis-kill");
  RedisServer redis(dir.path());
  Server api(dir.path(), {"--redis", redis.url(), "-q"}, "api");
  httplib::Client http = api.client();
  const std::vector<std::string> common = {"--device", "cpu", "--visibility-timeout", "2", "-q"};
  auto a = start_worker(redis, dir.path(), "wa", common);
  auto b = start_worker(redis, dir.path(), "wb", common);
  const std::string slow = id_of(post_model(http, kCesium, "resolution=320"));
  std::vector<std::string> small;
  for (int i = 0; i < 4; ++i)
    small.push_back(id_of(post_model(http, kSimple, "resolution=" + std::to_string(32 + 4 * i))));
  const json running = wait_running(http, slow, "anatomic distance");
  const std::string victim = running["worker"];
  INFO("killing " << victim);
  (victim == "wa" ? a : b)->stop(SIGKILL);
  const json done = wait_final(http, slow, 180);
  CHECK(done["status"] == "done");
  CHECK(done["attempts"] == 2);
  CHECK(done["worker"] != victim);
  CHECK(http.Get(("/v1/binds/" + slow + "/result").c_str())->body ==
        cli_result(kCesium, "--device cpu --resolution 320"));
  CHECK(hget(redis, slow, "completions") == "1");
  for (size_t i = 0; i < small.size(); ++i) {
    CHECK(wait_final(http, small[i])["status"] == "done");
    CHECK(hget(redis, small[i], "completions") == "1");
    CHECK(http.Get(("/v1/binds/" + small[i] + "/result").c_str())->body ==
          cli_result(kSimple, "--device cpu --resolution " + std::to_string(32 + 4 * i)));
  }
}

TEST_CASE("service (redis): a job delivered to three workers that all died is failed with the reason",
          "[service][redis]") {
  TempDir dir("aiw-redis-poison");
  RedisServer redis(dir.path());
  Server api(dir.path(), {"--redis", redis.url(), "-q"}, "api");
  httplib::Client http = api.client();
  const std::string id = id_of(post_model(http, kSimple, "resolution=32"));
  {  // three workers took it and died: a consumer read it, and its delivery count says 3
    aiw::RedisConnection c(redis.address());
    const aiw::RedisValue read = c.command({"XREADGROUP", "GROUP", aiw::redis_keys::kGroup, "dead", "COUNT", "1",
                                            "STREAMS", aiw::redis_keys::kQueue, ">"});
    const std::string entry = read[0][1][0][0].str;
    c.command({"XCLAIM", aiw::redis_keys::kQueue, aiw::redis_keys::kGroup, "dead", "0", entry, "RETRYCOUNT", "3"});
  }
  auto w = start_worker(redis, dir.path(), "w", {"--device", "cpu", "--visibility-timeout", "1", "-q"});
  const json j = wait_final(http, id, 30);
  CHECK(j["status"] == "failed");
  CHECK(j["error"]["code"] == "worker_lost");
  CHECK(j["error"]["message"].get<std::string>().find("stopped 3 workers") != std::string::npos);
  CHECK(http.Get(("/v1/binds/" + id + "/result").c_str())->status == 500);
  // the worker goes on with other jobs
  const std::string next = id_of(post_model(http, kSimple, "resolution=32"));
  CHECK(wait_final(http, next)["status"] == "done");
}

TEST_CASE("service (redis): serve --jobs runs workers too, cancel reaches the bind, bad ids and types answer",
          "[service][redis]") {
  TempDir dir("aiw-redis-cancel");
  RedisServer redis(dir.path());
  Server node(dir.path(), {"--redis", redis.url(), "--jobs", "1", "--visibility-timeout", "4", "-q"}, "node");
  httplib::Client http = node.client();
  // a first job builds the device's pipelines (once per worker), as any earlier job would have
  CHECK(wait_final(http, id_of(post_model(http, kSimple, "resolution=32")))["status"] == "done");
  const std::string id = id_of(post_model(http, kCesium, "resolution=512"));  // its distance stage takes seconds
  const std::string queued = id_of(post_model(http, kSimple, "resolution=32"));
  CHECK(json_of(http.Get(("/v1/binds/" + queued).c_str()))["position"] == 0);
  wait_running(http, id, "anatomic distance");
  const auto asked = std::chrono::steady_clock::now();
  CHECK(http.Delete(("/v1/binds/" + id).c_str())->status == 202);
  const json j = wait_final(http, id, 10);
  CHECK(j["status"] == "cancelled");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  INFO("cancelled " << took << " s after DELETE, in " << j["stage"] << " at " << j["fraction"]);
  // the bind stopped inside its distance stage (the next heartbeat brought the flag, the next bone saw it),
  // not at its end: how long that took depends on the machine's load, so it is printed, not bounded
  CHECK(j["stage"].get<std::string>().find("anatomic distance") != std::string::npos);
  CHECK(j["fraction"].get<double>() < 1.0);
  CHECK(wait_final(http, queued)["status"] == "done");
  CHECK(http.Get("/v1/binds/0123456789abcdef0123456789abcdef")->status == 404);
  CHECK(http.Get("/v1/binds/..%2f..%2fx")->status == 404);
  CHECK(http.Post("/v1/binds", "x", "text/html")->status == 415);
  CHECK(http.Post("/v1/binds", "glTF", "model/gltf-binary")->status == 422);
  CHECK(http.Get("/readyz")->status == 200);
}

TEST_CASE("service (redis): a worker stopped cleanly mid-bind queues its job again, not counted as lost",
          "[service][redis]") {
  TempDir dir("aiw-redis-stop");
  RedisServer redis(dir.path());
  Server api(dir.path(), {"--redis", redis.url(), "-q"}, "api");
  httplib::Client http = api.client();
  CHECK(run_aiw("worker --redis redis://127.0.0.1:1/0 -q").exit_code == 2);  // no Redis there: says so
  auto a = start_worker(redis, dir.path(), "wa", {"--device", "cpu", "--visibility-timeout", "30", "-q"});
  const std::string id = id_of(post_model(http, kCesium, "resolution=512"));
  wait_running(http, id, "anatomic distance");
  CHECK(a->stop(SIGTERM) == 0);
  const json back = json_of(http.Get(("/v1/binds/" + id).c_str()));
  CHECK(back["status"] == "queued");
  CHECK(back["attempts"] == 0);
  // another worker takes it at once (a fresh entry, not after the 30 s visibility timeout)
  const auto t_b = std::chrono::steady_clock::now();
  auto b = start_worker(redis, dir.path(), "wb", {"--device", "cpu", "--visibility-timeout", "30", "-q"});
  const json taken = wait_running(http, id, "");
  CHECK(taken["worker"] == "wb");
  // taken well before the visibility timeout; how long the bind then takes depends on the machine's load
  CHECK(std::chrono::steady_clock::now() - t_b < std::chrono::seconds(25));
  const json done = wait_final(http, id, 300);
  CHECK(done["status"] == "done");
  CHECK(done["attempts"] == 1);
  CHECK(done["worker"] == "wb");
}
