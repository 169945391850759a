// The embedded service end to end: a real `aiw serve` on an ephemeral loopback port, driven over HTTP
// (and by `aiw submit`): results byte-identical to `aiw bind`, bad uploads each with their status while
// the server keeps serving, cancel, restart recovery, tokens, idempotency, the web root.
#include <atomic>
#include <catch2/catch.hpp>
#include <fstream>
#include <thread>

#include "service_fixture.hpp"

using namespace aiw::test;
using nlohmann::json;

namespace {

std::string error_code(const httplib::Result& r) {
  REQUIRE(r);
  INFO(r->status << " " << r->body);
  return json::parse(r->body)["error"]["code"];
}

// A job that runs for a few seconds on the CPU path of this machine.
const std::string kSlowQuery = "resolution=200";

}  // namespace

TEST_CASE("service: 30 jobs from 10 concurrent clients over 3 workers, each byte-identical to aiw bind",
          "[service][slow]") {
  TempDir dir("aiw-svc-load");
  Server server(dir.path(), {"--jobs", "3", "--device", "cpu", "-q"});
  const std::vector<LoadCase> cases = {
      {kSimple, "resolution=32", "--resolution 32"},
      {kFigure, "resolution=40", "--resolution 40"},
      {kCesium, "resolution=32&max-influences=8", "--resolution 32 --max-influences 8"},
      {kFox, "resolution=32&neighbors=6", "--resolution 32 --neighbors 6"},
      {kSimple, "resolution=48&alpha=0.5", "--resolution 48 --alpha 0.5"}};
  std::vector<std::string> expected;
  for (const auto& c : cases) expected.push_back(cli_result(c.model, "--device cpu " + c.cli));
  const auto port = [&](int) { return server.port(); };
  const LoadOutcome out = run_clients(10, 3, cases, port, port);
  for (size_t job = 0; job < 30; ++job) {
    INFO("job " << job << ": " << out.problems[job]);
    CHECK(out.results[job] == expected[job % cases.size()]);
  }
  httplib::Client http = server.client();
  const auto m = http.Get("/metrics");
  REQUIRE(m);
  CHECK(m->body.find("aiw_jobs{state=\"done\"} 30") != std::string::npos);
  CHECK(m->body.find("aiw_bind_seconds_count 30") != std::string::npos);
  CHECK(m->body.find("aiw_workers 3") != std::string::npos);
}

TEST_CASE("service: bad uploads, options and ids each get their status, and the server keeps serving", "[service]") {
  TempDir dir("aiw-svc-bad");
  Server server(dir.path(),
                {"--jobs", "1", "--device", "cpu", "--max-upload-mib", "1", "--max-resolution", "128", "-q"});
  httplib::Client http = server.client();
  const std::string cesium = read_file(bundled(kCesium));  // ~480 KB

  SECTION("truncated") {
    const auto r = http.Post("/v1/binds", cesium.substr(0, cesium.size() / 2), "model/gltf-binary");
    CHECK(r->status == 422);
    CHECK(error_code(r) == "bad_input");
    CHECK(r->body.find("truncated") != std::string::npos);
  }
  SECTION("garbage") {
    std::string junk(5000, '\0');
    for (size_t i = 0; i < junk.size(); ++i) junk[i] = char((i * 2654435761u) >> 13);
    const auto r = http.Post("/v1/binds", junk, "model/gltf-binary");
    CHECK(r->status == 422);
    CHECK(error_code(r) == "bad_input");
  }
  SECTION("empty") {
    const auto r = http.Post("/v1/binds", "", "model/gltf-binary");
    CHECK(r->status == 422);
    CHECK(r->body.find("empty") != std::string::npos);
  }
  SECTION("oversized, declared") {
    const auto r = http.Post("/v1/binds", std::string(size_t(1.5 * (1 << 20)), 'x'), "model/gltf-binary");
    REQUIRE(r);
    CHECK(r->status == 413);
    CHECK(error_code(r) == "too_large");
  }
  SECTION("oversized, declared far past the cap: refused before a byte of the body is read") {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string answer = raw_http(server.port(),
                                        "POST /v1/binds HTTP/1.1\r\nHost: x\r\nContent-Type: "
                                        "model/gltf-binary\r\nContent-Length: 10000000000\r\n\r\nglTF");
    CHECK(answer.rfind("HTTP/1.1 413", 0) == 0);
    CHECK(answer.find("too_large") != std::string::npos);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
    const std::string asked = raw_http(server.port(),
                                       "POST /v1/binds HTTP/1.1\r\nHost: x\r\nContent-Type: "
                                       "model/gltf-binary\r\nContent-Length: 2000000\r\n"
                                       "Expect: 100-continue\r\n\r\n");
    CHECK(asked.rfind("HTTP/1.1 413", 0) == 0);  // instead of 100 Continue
  }
  SECTION("oversized, chunked (no length: refused while reading)") {
    size_t sent = 0;
    const auto r = http.Post(
        "/v1/binds",
        [&](size_t, httplib::DataSink& sink) {
          if (sent >= (size_t(32) << 20)) {
            sink.done();
            return true;
          }
          const std::string chunk(64 << 10, 'y');
          sent += chunk.size();
          return sink.write(chunk.data(), chunk.size());
        },
        "model/gltf-binary");
    if (r) {
      CHECK(r->status == 413);
    }
    CHECK(sent < (size_t(32) << 20));  // the server stopped reading long before the client was done
  }
  SECTION("wrong type") {
    const auto r = http.Post("/v1/binds", cesium, "text/plain");
    CHECK(r->status == 415);
    CHECK(error_code(r) == "unsupported_type");
  }
  SECTION("bad options") {
    CHECK(error_code(post_model(http, kSimple, "resolution=5")) == "bad_options");
    CHECK(post_model(http, kSimple, "resolution=256")->body.find("--max-resolution") != std::string::npos);
    CHECK(post_model(http, kSimple, "colour=red")->status == 400);
    CHECK(post_model(http, kSimple, "alpha=2")->status == 400);
    CHECK(post_model(http, kSimple, "threads=64")->status == 400);
  }
  SECTION("unknown and path-like ids") {
    for (const char* path :
         {"/v1/binds/0123456789abcdef0123456789abcdef", "/v1/binds/nope", "/v1/binds/..%2F..%2F..%2Fetc%2Fpasswd",
          "/v1/binds/0123456789abcdef0123456789abcdef/result", "/v1/binds/%2e%2e/result", "/v1/binds/../../status.json",
          "/v1/nothing"}) {
      const auto r = http.Get(path);
      INFO(path);
      REQUIRE(r);
      CHECK(r->status == 404);
      CHECK(error_code(r) == "not_found");
    }
    CHECK(http.Delete("/v1/binds/0123456789abcdef0123456789abcdef")->status == 404);
  }
  SECTION("a file the bind cannot use fails its job alone, with the CLI's message and exit code") {
    const std::string id = id_of(post_model(http, kSimple, "resolution=32&exclude-joints=*"));
    const json j = wait_final(http, id);
    CHECK(j["status"] == "failed");
    CHECK(j["error"]["code"] == "cannot_bind");
    CHECK(j["error"]["exit_code"] == 4);
    CHECK(j["error"]["message"].get<std::string>().find("no joint can carry weight") != std::string::npos);
    const auto r = http.Get(("/v1/binds/" + id + "/result").c_str());
    CHECK(r->status == 422);
  }
  // whatever came before, the server still binds
  const std::string id = id_of(post_model(http, kSimple, "resolution=32"));
  CHECK(wait_final(http, id)["status"] == "done");
  CHECK(http.Get(("/v1/binds/" + id + "/result").c_str())->body == cli_result(kSimple, "--device cpu --resolution 32"));
  CHECK(http.Get("/healthz")->status == 200);
  CHECK(server.process().running());
}

TEST_CASE("service: status, 409 until done, report and preview, idempotent retries", "[service]") {
  TempDir dir("aiw-svc-status");
  Server server(dir.path(), {"--jobs", "1", "-q"});  // --device auto: lavapipe, so there is a preview
  httplib::Client http = server.client();
  const auto slow = post_model(http, kCesium, "resolution=96");
  const std::string first = id_of(slow);
  CHECK(slow->get_header_value("Location") == "/v1/binds/" + first);
  httplib::Headers key = {{"Idempotency-Key", "upload-42"}};
  const auto a = http.Post("/v1/binds?resolution=40", key, read_file(bundled(kFigure)), "model/gltf-binary");
  const std::string second = id_of(a);
  const json queued = json_of(http.Get(("/v1/binds/" + second).c_str()));
  if (queued["status"] == "queued") {
    CHECK(queued["position"] == 0);
    CHECK(http.Get(("/v1/binds/" + second + "/result").c_str())->status == 409);
  }
  const auto again = http.Post("/v1/binds?resolution=40", key, read_file(bundled(kFigure)), "model/gltf-binary");
  CHECK(id_of(again) == second);
  CHECK(again->get_header_value("Idempotent-Replayed") == "true");

  const json done = wait_final(http, second);
  REQUIRE(done["status"] == "done");
  CHECK(done["timings"]["running_seconds"].get<double>() > 0);
  CHECK(done["options"]["resolution"] == 40);
  const auto report = http.Get(("/v1/binds/" + second + "/report").c_str());
  REQUIRE(report->status == 200);
  const json rep = json::parse(report->body);
  CHECK(rep["aiw_report"] == 1);
  CHECK(rep["options"]["resolution"] == 40);
  const auto png = http.Get(("/v1/binds/" + second + "/preview.png").c_str());
  REQUIRE(png->status == 200);
  CHECK(png->get_header_value("Content-Type") == "image/png");
  CHECK(png->body.substr(1, 3) == "PNG");
  CHECK(http.Get(("/v1/binds/" + second + "/result").c_str())->body == cli_result(kFigure, "--resolution 40"));
  CHECK(wait_final(http, first)["status"] == "done");
}

TEST_CASE("service: DELETE cancels a queued job at once and a running bind inside its stage", "[service]") {
  TempDir dir("aiw-svc-cancel");
  Server server(dir.path(), {"--jobs", "1", "--device", "gpu", "-q"});  // the cancel lands in the GPU relaxation
  httplib::Client http = server.client();
  // a first job builds the device's pipelines (once per server), as any earlier job would have
  CHECK(wait_final(http, id_of(post_model(http, kSimple, "resolution=32")))["status"] == "done");
  const std::string running = id_of(post_model(http, kCesium, "resolution=320"));  // a distance stage of seconds
  const std::string queued = id_of(post_model(http, kCesium, "resolution=32"));
  // the first reaches its distance stage
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const json j = json_of(http.Get(("/v1/binds/" + running).c_str()));
    if (j["stage"].get<std::string>().find("anatomic distance") != std::string::npos) break;
    REQUIRE(j["status"] != "done");
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto q = http.Delete(("/v1/binds/" + queued).c_str());
  CHECK(q->status == 202);
  CHECK(json::parse(q->body)["status"] == "cancelled");
  const auto asked = std::chrono::steady_clock::now();
  const auto r = http.Delete(("/v1/binds/" + running).c_str());
  CHECK(r->status == 202);
  const json j = wait_final(http, running, 10);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  CHECK(j["status"] == "cancelled");
  INFO("cancelled " << took << " s after DELETE, in " << j["stage"] << " at " << j["fraction"]);
  // it stopped inside the relaxation (after a batch of passes), not at the stage's end; the time it took
  // depends on the machine's load, so it is printed, not bounded
  CHECK(j["stage"].get<std::string>().find("anatomic distance") != std::string::npos);
  CHECK(j["fraction"].get<double>() < 1.0);
  CHECK(http.Get(("/v1/binds/" + running + "/result").c_str())->status == 409);
  CHECK(http.Delete(("/v1/binds/" + running).c_str())->status == 409);  // already final
  const auto m = http.Get("/metrics");
  CHECK(m->body.find("aiw_device_memory_bytes 0\n") != std::string::npos);  // freed
  // and the worker goes on
  const std::string next = id_of(post_model(http, kSimple, "resolution=32"));
  CHECK(wait_final(http, next)["status"] == "done");
}

TEST_CASE("service: a restarted server finishes the jobs it had queued and re-runs the one it was running",
          "[service][slow]") {
  TempDir dir("aiw-svc-restart");
  std::vector<std::string> ids;
  {
    Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q"});
    httplib::Client http = server.client();
    ids.push_back(id_of(post_model(http, kCesium, kSlowQuery)));
    for (int i = 0; i < 3; ++i)
      ids.push_back(id_of(post_model(http, kSimple, "resolution=" + std::to_string(32 + 8 * i))));
    for (;;) {  // the slow one is running
      if (json_of(http.Get(("/v1/binds/" + ids[0]).c_str()))["status"] == "running") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    server.process().stop(SIGKILL);  // no chance to save anything
  }
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q"}, "serve2");
  httplib::Client http = server.client();
  const json first = wait_final(http, ids[0], 180);
  CHECK(first["status"] == "done");
  CHECK(first["attempts"] == 2);
  for (int i = 1; i < 4; ++i) {
    const json j = wait_final(http, ids[size_t(i)]);
    CHECK(j["status"] == "done");
    CHECK(http.Get(("/v1/binds/" + ids[size_t(i)] + "/result").c_str())->body ==
          cli_result(kSimple, "--device cpu --resolution " + std::to_string(32 + 8 * (i - 1))));
  }
}

TEST_CASE("service: a job that was running at three stops of the server is failed, not run a fourth time",
          "[service]") {
  TempDir dir("aiw-svc-crashloop");
  std::string id;
  {
    Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q", "--max-queue", "4"});
    httplib::Client http = server.client();
    id = id_of(post_model(http, kSimple, "resolution=32"));
    wait_final(http, id);
  }
  // as if the server had died during its third run
  const fs::path status = dir / "store" / "jobs" / id / "status.json";
  json j = json::parse(read_file(status));
  j["status"] = "running";
  j["attempts"] = 3;
  write_file(status, j.dump());
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q"}, "serve2");
  httplib::Client http = server.client();
  const json after = json_of(http.Get(("/v1/binds/" + id).c_str()));
  CHECK(after["status"] == "failed");
  CHECK(after["error"]["code"] == "worker_lost");
  CHECK(http.Get(("/v1/binds/" + id + "/result").c_str())->status == 500);
}

TEST_CASE("service: off loopback a token is required, and with tokens /v1 needs the right one", "[service]") {
  TempDir dir("aiw-svc-token");
  // refused before it binds the address
  const CommandResult refused = run_aiw("serve --listen 0.0.0.0:0 --store " + (dir / "s").string());
  CHECK(refused.exit_code == 2);
  CHECK(refused.output.find("--token-file") != std::string::npos);
  write_file(dir / "tokens", "0123456789abcdef0123\n");
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q", "--token-file", (dir / "tokens").string()});
  httplib::Client http = server.client();
  CHECK(http.Get("/healthz")->status == 200);
  const auto none = post_model(http, kSimple, "resolution=32");
  CHECK(none->status == 401);
  CHECK(none->get_header_value("WWW-Authenticate") == "Bearer");
  CHECK(http.Get("/metrics")->status == 401);
  http.set_bearer_token_auth("0123456789abcdef0124");
  CHECK(post_model(http, kSimple, "resolution=32")->status == 403);
  CHECK(http.Get("/v1/binds/0123456789abcdef0123456789abcdef")->status == 403);
  http.set_bearer_token_auth("0123456789abcdef0123");
  const std::string id = id_of(post_model(http, kSimple, "resolution=32"));
  CHECK(wait_final(http, id)["status"] == "done");
  CHECK(http.Get("/metrics")->status == 200);
}

TEST_CASE("service: the web page is served from --web-root, a JSON pointer without one", "[service]") {
  TempDir dir("aiw-svc-web");
  fs::create_directories(dir / "web");
  write_file(dir / "web/index.html", "<!doctype html><title>aiw</title>");
  write_file(dir / "secret", "no");
  Server with(dir.path(), {"--jobs", "1", "--device", "cpu", "-q", "--web-root", (dir / "web").string()}, "web");
  httplib::Client a = with.client();
  const auto page = a.Get("/");
  REQUIRE(page->status == 200);
  CHECK(page->body.find("<title>aiw</title>") != std::string::npos);
  CHECK(page->get_header_value("Content-Type").find("text/html") == 0);
  CHECK(a.Get("/../secret")->status == 404);
  CHECK(a.Get("/%2e%2e/secret")->status == 404);
  CHECK(a.Get("/missing.js")->status == 404);
  Server without(dir.path(),
                 {"--jobs", "1", "--device", "cpu", "-q", "--web-root", (dir / "none").string(), "--store",
                  (dir / "store2").string()},
                 "noweb");
  httplib::Client b = without.client();
  const json pointer = json_of(b.Get("/"));
  CHECK(pointer["api"] == "/v1/binds");
}

TEST_CASE("service: aiw submit uploads, follows and downloads, with aiw bind's bytes and exit codes", "[service]") {
  TempDir dir("aiw-svc-submit");
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q"});
  const std::string out = (dir / "out.glb").string(), rep = (dir / "rep.json").string();
  const CommandResult ok = run_aiw("submit " + bundled(kFox) + " -o " + out + " --server " + server.url() +
                                   " --resolution 40 --max-influences 6 --report " + rep);
  INFO(ok.output);
  REQUIRE(ok.exit_code == 0);
  CHECK(ok.output.find("job ") != std::string::npos);
  CHECK(read_file(out) == cli_result(kFox, "--device cpu --resolution 40 --max-influences 6"));
  CHECK(json::parse(read_file(rep))["options"]["max_influences"] == 6);
  const CommandResult fails = run_aiw("submit " + bundled(kSimple) + " -o " + (dir / "x.glb").string() + " --server " +
                                      server.url() + " --resolution 32 --exclude-joints '*' -q");
  CHECK(fails.exit_code == 4);
  CHECK(fails.output.find("no joint can carry weight") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x.glb"));
  write_file(dir / "junk.glb", "junk");
  CHECK(run_aiw("submit " + (dir / "junk.glb").string() + " -o " + (dir / "y.glb").string() + " --server " +
                server.url() + " -q")
            .exit_code == 3);
  CHECK(run_aiw("submit " + bundled(kSimple) + " -o " + (dir / "y.glb").string() + " --server " + server.url() +
                " --resolution 4096 -q")
            .exit_code == 2);
  CHECK(run_aiw("submit " + bundled(kSimple) + " -o " + (dir / "y.glb").string() + " --server http://127.0.0.1:1 -q")
            .exit_code == 6);
}

TEST_CASE("service: an AIW upload (manifest and meshes as parts) binds like aiw bind --anatomy", "[service]") {
  TempDir dir("aiw-svc-aiw");
  fs::create_directories(dir / "anatomy/bones");
  auto box = [](const fs::path& p, double z0, double z1) {
    std::ofstream f(p);
    for (int i = 0; i < 8; ++i)
      f << "v " << ((i & 1) ? 0.3 : -0.3) << " " << ((i & 2) ? 0.3 : -0.3) << " " << ((i & 4) ? z1 : z0) << "\n";
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  };
  box(dir / "anatomy/bones/lower.obj", -4.0, -0.8);
  box(dir / "anatomy/bones/upper.obj", 0.8, 4.0);
  const json manifest = {{"aiw_anatomy", 1},
                         {"units", "m"},
                         {"bones",
                          {{{"name", "Lower"}, {"joint", "Bone"}, {"meshes", {"bones/lower.obj"}}},
                           {{"name", "Upper"}, {"joint", "Bone.001"}, {"meshes", {"bones/upper.obj"}}}}}};
  write_file(dir / "anatomy/anatomy.json", manifest.dump(2));
  const std::string m = (dir / "anatomy/anatomy.json").string();
  const CommandResult cli = run_aiw("bind " + bundled(kSimple) + " -o " + (dir / "cli.glb").string() +
                                    " --device cpu --resolution 40 -q --anatomy " + m);
  REQUIRE(cli.exit_code == 0);
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q"});
  const CommandResult sub = run_aiw("submit " + bundled(kSimple) + " -o " + (dir / "srv.glb").string() + " --server " +
                                    server.url() + " --resolution 40 -q --anatomy " + m);
  INFO(sub.output);
  REQUIRE(sub.exit_code == 0);
  CHECK(read_file(dir / "srv.glb") == read_file(dir / "cli.glb"));

  // a manifest naming a mesh that was not uploaded is refused with the manifest's message
  httplib::Client http = server.client();
  httplib::MultipartFormDataItems items = {
      {"model", read_file(bundled(kSimple)), "RiggedSimple.glb", "model/gltf-binary"},
      {"anatomy", manifest.dump(), "anatomy.json", "application/json"},
      {"mesh", read_file(dir / "anatomy/bones/lower.obj"), "bones/lower.obj", ""}};
  const auto r = http.Post("/v1/binds?resolution=40", items);
  CHECK(r->status == 422);
  CHECK(r->body.find("bones/upper.obj") != std::string::npos);
  items.push_back({"mesh", "x", "../../etc/passwd", ""});
  CHECK(http.Post("/v1/binds", items)->status == 400);
  httplib::MultipartFormDataItems stray = {{"model", read_file(bundled(kSimple)), "a.glb", ""}, {"what", "x", "", ""}};
  CHECK(error_code(http.Post("/v1/binds", stray)) == "bad_options");
}
