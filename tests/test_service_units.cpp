// The service's parts on their own: job ids, option parsing, tokens, static file paths, loading from
// bytes, the bind job (the same bytes as `aiw bind`), progress sinks and cancellation (CPU and GPU).
#include <atomic>
#include <catch2/catch.hpp>
#include <set>
#include <thread>

#include "core/progress.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/bind_job.hpp"
#include "service/auth.hpp"
#include "service/job.hpp"
#include "service/job_id.hpp"
#include "service/job_options.hpp"
#include "service/static_files.hpp"
#include "test_gpu_context.hpp"
#include "test_util.hpp"

using namespace aiw;
using aiw::test::TempDir;
namespace fs = std::filesystem;

namespace {

std::string model_path(const std::string& m) { return aiw::test::data_path("rigged/" + m).string(); }

JobOptions parse(const std::multimap<std::string, std::string>& q, const nlohmann::json* j = nullptr) {
  return parse_job_options(q, j, 1024);
}

std::string usage_error(const std::multimap<std::string, std::string>& q, const nlohmann::json* j = nullptr) {
  try {
    parse(q, j);
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Usage);
    return e.what();
  }
  FAIL("no error for the options");
  return "";
}

}  // namespace

TEST_CASE("service: job ids are random 128-bit hex and checked strictly", "[service]") {
  std::set<std::string> ids;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = new_job_id();
    CHECK(is_job_id(id));
    ids.insert(id);
  }
  CHECK(ids.size() == 1000);
  for (const char* bad :
       {"", "../../etc/passwd", "0123456789abcdef0123456789abcde", "0123456789abcdef0123456789abcdef0",
        "0123456789ABCDEF0123456789abcdef", "0123456789abcdef0123456789abcde/", "..%2f..%2fstatus.json"})
    CHECK_FALSE(is_job_id(bad));
}

TEST_CASE("service: job options take aiw bind's names, defaults and limits, and refuse anything else", "[service]") {
  const JobOptions d = parse({});
  const BindOptions cli;  // aiw bind's defaults
  CHECK(d.bind.resolution == 256);
  CHECK(d.bind.weights.alpha == cli.weights.alpha);
  CHECK(d.bind.weights.max_influences == cli.weights.max_influences);
  CHECK(d.bind.weights.prune == cli.weights.prune);
  CHECK(d.bind.neighbors == 26);
  CHECK(d.preview == "auto");

  const JobOptions o = parse({{"resolution", "64"},
                              {"alpha", "0.5"},
                              {"max-influences", "8"},
                              {"neighbors", "6"},
                              {"include-joints", "a*,b?"},
                              {"verify", "true"}});
  CHECK(o.bind.resolution == 64);
  CHECK(o.bind.weights.alpha == 0.5);
  CHECK(o.bind.weights.max_influences == 8);
  CHECK(o.bind.neighbors == 6);
  CHECK(o.bind.joints.include == std::vector<std::string>{"a*", "b?"});
  CHECK(o.verify);
  // to_json reads back to the same options
  const JobOptions back = job_options_from_json(o.to_json(), 1024);
  CHECK(back.to_json() == o.to_json());
  // the rig rules of aiw bind --disable-rules / --chain-sharpness / --end-sharpness
  const JobOptions rules =
      parse({{"disable-rules", "tip-nodes,bone-axis"}, {"chain-sharpness", "3"}, {"end-sharpness", "2.5"}});
  CHECK_FALSE(rules.bind.joints.rules.tip_nodes);
  CHECK_FALSE(rules.bind.joints.rules.bone_axis);
  CHECK(rules.bind.joints.rules.far_joints);
  CHECK(rules.bind.joints.rules.chain_power == 3.0);
  CHECK(rules.bind.joints.rules.end_power == 2.5);
  CHECK(job_options_from_json(rules.to_json(), 1024).to_json() == rules.to_json());
  CHECK_THROWS(parse({{"disable-rules", "tips"}}));
  // aiw bind --weights
  CHECK(d.bind.weights.method == WeightMethod::Auto);
  const JobOptions eq2 = parse({{"weights", "eq2"}});
  CHECK(eq2.bind.weights.method == WeightMethod::Eq2);
  CHECK(job_options_from_json(eq2.to_json(), 1024).bind.weights.method == WeightMethod::Eq2);
  CHECK(usage_error({{"weights", "blender"}}).find("auto, heat or eq2") != std::string::npos);
  CHECK(d.bind.weights.facing == cli.weights.facing);
  CHECK(parse({{"facing", "0"}}).bind.weights.facing == 0.0);
  CHECK_THROWS(parse({{"facing", "-1"}}));
  CHECK(d.bind.weights.visibility == cli.weights.visibility);
  CHECK(d.bind.weights.chain_handover == cli.weights.chain_handover);
  CHECK_FALSE(parse({{"visibility", "false"}}).bind.weights.visibility);
  CHECK_THROWS(parse({{"visibility", "maybe"}}));
  CHECK(parse({{"chain-handover", "0"}}).bind.weights.chain_handover == 0.0);
  CHECK_THROWS(parse({{"chain-handover", "1.5"}}));

  const nlohmann::json j = {{"resolution", 48}, {"exclude-joints", {"x", "y"}}, {"prune", 0}};
  const JobOptions fromj = parse({}, &j);
  CHECK(fromj.bind.resolution == 48);
  CHECK(fromj.bind.joints.exclude == std::vector<std::string>{"x", "y"});
  CHECK(fromj.bind.weights.prune == 0);

  CHECK(usage_error({{"resolution", "7"}}).find("8..2048") != std::string::npos);
  CHECK(usage_error({{"resolution", "2048"}}).find("--max-resolution") != std::string::npos);
  CHECK(usage_error({{"resolution", "12x"}}).find("not an integer") != std::string::npos);
  CHECK(usage_error({{"alpha", "nan"}}).find("not a number") != std::string::npos);
  CHECK(usage_error({{"alpha", "1.5"}}).find("outside") != std::string::npos);
  CHECK(usage_error({{"neighbors", "18"}}).find("6 or 26") != std::string::npos);
  CHECK(usage_error({{"verify", "yes"}}).find("true or false") != std::string::npos);
  CHECK(usage_error({{"resolutoin", "64"}}).find("unknown option 'resolutoin'") != std::string::npos);
  CHECK(usage_error({{"max_influences", "4"}}).find("did you mean max-influences") != std::string::npos);
  CHECK(usage_error({{"threads", "4"}}).find("set by the server") != std::string::npos);
  CHECK(usage_error({{"resolution", "64"}, {"resolution", "65"}}).find("more than once") != std::string::npos);
  const nlohmann::json both = {{"resolution", 64}};
  CHECK(usage_error({{"resolution", "64"}}, &both).find("both") != std::string::npos);
  const nlohmann::json not_object = nlohmann::json::array();
  CHECK(usage_error({}, &not_object).find("JSON object") != std::string::npos);

  CHECK(safe_label("../../etc/passwd", "x") == "x");
  CHECK(safe_label("a/b c.glb", "x") == "a_b_c.glb");
  CHECK(safe_label(".hidden", "x") == "x");
  CHECK(safe_label("Fox.glb", "x") == "Fox.glb");
}

TEST_CASE("service: tokens are compared in constant time and loaded strictly", "[service]") {
  CHECK(constant_time_equal("abcdefghijklmnop", "abcdefghijklmnop"));
  CHECK_FALSE(constant_time_equal("abcdefghijklmnop", "abcdefghijklmnoq"));
  CHECK_FALSE(constant_time_equal("abcdefghijklmnop", "abcdefghijklmno"));
  CHECK_FALSE(constant_time_equal("", "a"));
  CHECK(bearer_token("Bearer xyz") == "xyz");
  CHECK(bearer_token("Basic xyz").empty());
  CHECK_FALSE(token_allowed({"0123456789abcdef"}, ""));
  CHECK(token_allowed({"x123456789abcdef", "0123456789abcdef"}, "0123456789abcdef"));
  TempDir dir("aiw-tokens");
  aiw::test::write_file(dir / "t", "# comment\n\n  0123456789abcdef  \nfedcba9876543210fedcba\n");
  CHECK(load_tokens((dir / "t").string()) == std::vector<std::string>{"0123456789abcdef", "fedcba9876543210fedcba"});
  aiw::test::write_file(dir / "short", "abc\n");
  CHECK_THROWS_WITH(load_tokens((dir / "short").string()), Catch::Contains("shorter than 16"));
  aiw::test::write_file(dir / "empty", "# nothing\n");
  CHECK_THROWS_WITH(load_tokens((dir / "empty").string()), Catch::Contains("no token"));
  CHECK(is_loopback_host("127.0.0.1"));
  CHECK(is_loopback_host("::1"));
  CHECK_FALSE(is_loopback_host("0.0.0.0"));
  CHECK_FALSE(is_loopback_host("10.1.2.3"));
}

TEST_CASE("service: static files stay inside the web root", "[service]") {
  TempDir dir("aiw-web");
  fs::create_directories(dir / "web/sub");
  aiw::test::write_file(dir / "web/index.html", "<p>hi</p>");
  aiw::test::write_file(dir / "web/sub/a.js", "x");
  aiw::test::write_file(dir / "secret.txt", "no");
  aiw::test::write_file(dir / "web/.hidden", "no");
  fs::create_symlink(dir / "secret.txt", dir / "web/link.txt");
  const std::string root = (dir / "web").string();
  std::string redirect;
  auto get = [&](const std::string& p) { return find_static_file(root, p, redirect); };
  REQUIRE(get("/"));
  CHECK(get("/")->bytes == "<p>hi</p>");
  CHECK(get("/")->content_type.find("text/html") == 0);
  REQUIRE(get("/sub/a.js"));
  CHECK(get("/sub/a.js")->content_type.find("javascript") != std::string::npos);
  CHECK_FALSE(get("/sub"));
  CHECK(redirect == "/sub/");
  for (const char* bad : {"/../secret.txt", "/sub/../../secret.txt", "/.hidden", "/link.txt", "//etc/passwd",
                          "/sub/%2e%2e/x", "/a b", "/nope.html", "relative"})
    CHECK_FALSE(get(bad));
  CHECK_FALSE(find_static_file("", "/", redirect));
  CHECK_FALSE(find_static_file((dir / "missing").string(), "/", redirect));
}

TEST_CASE("service: a glTF loads the same from bytes as from its file, and bytes never open a file", "[service]") {
  for (const std::string m : {"khronos-CesiumMan/CesiumMan.glb", "khronos-Fox/Fox.glb"}) {
    const GltfDocument a = load_gltf(model_path(m));
    const GltfDocument b = load_gltf_bytes(aiw::test::read_file(model_path(m)), "upload.glb");
    REQUIRE(a.primitives.size() == b.primitives.size());
    for (size_t i = 0; i < a.primitives.size(); ++i) CHECK(a.primitives[i].positions == b.primitives[i].positions);
    CHECK(b.path == "upload.glb");
  }
  // SimpleSkin keeps its buffers in .bin files next to it: from bytes those are refused, not opened
  const std::string gltf = aiw::test::read_file(model_path("khronos-SimpleSkin/SimpleSkin.gltf"));
  CHECK_THROWS_WITH(load_gltf_bytes(gltf, "upload.gltf"), Catch::Contains("upload.gltf"));
  CHECK_THROWS_WITH(load_gltf_bytes("", "upload.glb"), Catch::Contains("empty"));
  CHECK_THROWS_WITH(load_gltf_bytes("glTF\x02\0\0\0", "upload.glb"), Catch::Contains("truncated"));
}

TEST_CASE("service: a progress sink sees every stage, and a cancel flag stops at the next report", "[service]") {
  Progress p(false);
  std::vector<std::pair<std::string, double>> seen;
  p.set_sink([&](const std::string& s, double f) { seen.push_back({s, f}); });
  std::atomic<bool> cancel{false};
  p.set_cancel_flag(&cancel);
  p.stage("one");
  p.update(0.5);
  p.end();
  REQUIRE(seen.size() == 3);
  CHECK(seen[0] == std::pair<std::string, double>{"one", 0.0});
  CHECK(seen[1].second == 0.5);
  CHECK(seen[2].second == 1.0);
  cancel = true;
  CHECK_THROWS_AS(p.update(0.6), Cancelled);
  CHECK_THROWS_AS(p.stage("two"), Cancelled);
  try {
    p.check_cancelled();
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Cancelled);
    CHECK(e.exit_code() == 8);
  }
}

TEST_CASE("service: the bind job gives aiw bind's bytes, and a cancelled one stops in its distance stage",
          "[service]") {
  BindJobInput in;
  in.label = "CesiumMan.glb";
  in.bytes = aiw::test::read_file(model_path("khronos-CesiumMan/CesiumMan.glb"));
  BindJobOptions opt;
  opt.bind.resolution = 40;
  opt.output_label = "out.glb";
  Progress quiet(false);
  const BindJobResult ok = run_bind_job(in, opt, nullptr, quiet);
  REQUIRE_FALSE(ok.error);
  TempDir dir("aiw-job");
  const auto r = aiw::test::run_aiw("bind " + model_path("khronos-CesiumMan/CesiumMan.glb") + " -o " +
                                    (dir / "cli.glb").string() + " --resolution 40 --device cpu -q");
  REQUIRE(r.exit_code == 0);
  CHECK(ok.glb == aiw::test::read_file(dir / "cli.glb"));
  CHECK(ok.report["input"] == "CesiumMan.glb");
  CHECK(ok.report["stages"].size() >= 7);

  std::atomic<bool> cancel{false};
  std::string cancelled_in;
  Progress p(false);
  p.set_cancel_flag(&cancel);
  p.set_sink([&](const std::string& s, double) {
    if (s.find("anatomic distance") != std::string::npos && !cancel) cancelled_in = s, cancel = true;
  });
  const BindJobResult stopped = run_bind_job(in, opt, nullptr, p);
  REQUIRE(stopped.error);
  CHECK(stopped.error->kind == ErrorKind::Cancelled);
  CHECK(stopped.glb.empty());
  CHECK(cancelled_in.find("anatomic distance") != std::string::npos);

  BindJobInput bad = in;
  bad.bytes = "not a glTF";
  const BindJobResult failed = run_bind_job(bad, opt, nullptr, quiet);
  REQUIRE(failed.error);
  CHECK(failed.error->kind == ErrorKind::Input);
  CHECK(failed.error->message.find("CesiumMan.glb") != std::string::npos);
}

TEST_CASE("service: a bind cancelled during the GPU relaxation frees its device memory", "[service][gpu]") {
  VulkanContext* gpu = aiw::test::gpu_test_context();
  if (!gpu) return;
  BindJobInput in;
  in.label = "CesiumMan.glb";
  in.bytes = aiw::test::read_file(model_path("khronos-CesiumMan/CesiumMan.glb"));
  BindJobOptions opt;
  opt.bind.resolution = 64;
  std::atomic<bool> cancel{false};
  uint64_t at_stage = 0;
  Progress p(false);
  p.set_cancel_flag(&cancel);
  p.set_sink([&](const std::string& s, double) {
    if (s.find("anatomic distance") != std::string::npos && !cancel) {
      at_stage = gpu->allocated_bytes();
      gpu->reset_peak_allocated();
      std::thread([&] { cancel = true; }).join();  // as DELETE does, from another thread
    }
  });
  const uint64_t before = gpu->allocated_bytes();
  const BindJobResult r = run_bind_job(in, opt, gpu, p);
  REQUIRE(r.error);
  CHECK(r.error->kind == ErrorKind::Cancelled);
  CHECK(gpu->allocated_bytes() == before);
  CHECK(gpu->peak_allocated_bytes() > at_stage);  // the relaxation had its buffers when it stopped after a batch
  // the context still works for the next job
  Progress q(false);
  const BindJobResult again = run_bind_job(in, opt, gpu, q);
  CHECK_FALSE(again.error);
  CHECK(gpu->allocated_bytes() == before);
  aiw::test::check_validation_clean(*gpu);
}
