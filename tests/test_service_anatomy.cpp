// The service's anatomy=auto (issue #14 through the service): a real `aiw serve` fits the full-body
// template into an uploaded humanoid and binds with it, byte-identical to `aiw bind --anatomy auto`; a
// quadruped is refused at upload with the CLI's message; rig and map are checked like the CLI's.
#include <catch2/catch.hpp>

#include "service_fixture.hpp"

using namespace aiw::test;
using nlohmann::json;

namespace {

const std::string kFarmer = "quaternius-MenFarmer/Farmer.glb";

// Downloads a done job's result (REQUIRE-s done).
std::string result_of(httplib::Client& http, const std::string& id) {
  const json s = wait_final(http, id, 300);
  INFO(s.dump());
  REQUIRE(s["status"] == "done");
  const auto r = http.Get(("/v1/binds/" + id + "/result").c_str());
  REQUIRE(r);
  REQUIRE(r->status == 200);
  return r->body;
}

}  // namespace

TEST_CASE("service: anatomy=auto binds a humanoid like aiw bind --anatomy auto, and refuses a quadruped",
          "[service][anatomy-fit]") {
  TempDir dir("aiw-svc-auto");
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "-q"});
  httplib::Client http = server.client();
  const std::string expected = cli_result(kFarmer, "--device cpu --resolution 64 --anatomy auto");

  SECTION("query parameters, then the status and the report say it") {
    const std::string id = id_of(post_model(http, kFarmer, "resolution=64&anatomy=auto&rig=quaternius"));
    CHECK(result_of(http, id) == expected);
    const json s = json_of(http.Get(("/v1/binds/" + id).c_str()));
    CHECK(s["options"]["anatomy"] == "auto");
    CHECK(s["options"]["rig"] == "quaternius");
    const json rep = json_of(http.Get(("/v1/binds/" + id + "/report").c_str()));
    CHECK(rep["mode"] == "AIW");
    CHECK(rep.contains("anatomy_fit"));
  }
  SECTION("the options part, with a joint map") {
    httplib::MultipartFormDataItems items;
    items.push_back({"model", read_file(bundled(kFarmer)), "Farmer.glb", "model/gltf-binary"});
    const json options = {
        {"resolution", 64}, {"anatomy", "auto"}, {"map", {{"aiw_joint_map", 1}, {"joints", {{"head", "Head"}}}}}};
    items.push_back({"options", options.dump(), "options.json", "application/json"});
    CHECK(result_of(http, id_of(http.Post("/v1/binds", items))) == expected);
  }
  SECTION("aiw submit --anatomy auto") {
    const std::string out = (dir / "submitted.glb").string();
    const CommandResult r = run_aiw("submit " + bundled(kFarmer) + " -o " + out + " --server " + server.url() +
                                    " --resolution 64 --anatomy auto -q");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(read_file(out) == expected);
  }
  SECTION("a quadruped is refused at upload, with the CLI's message and exit code") {
    const auto r = post_model(http, kFox, "resolution=32&anatomy=auto");
    REQUIRE(r);
    INFO(r->body);
    CHECK(r->status == 422);
    CHECK(json::parse(r->body)["error"]["code"] == "cannot_bind");
    CHECK(r->body.find("not a standing humanoid") != std::string::npos);
    CHECK(r->body.find("without --anatomy") != std::string::npos);
    const CommandResult s = run_aiw("submit " + bundled(kFox) + " -o " + (dir / "fox.glb").string() + " --server " +
                                    server.url() + " --resolution 32 --anatomy auto -q");
    CHECK(s.exit_code == 4);
    CHECK(s.output.find("not a standing humanoid") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "fox.glb"));
  }
  SECTION("bad anatomy, rig and map options are 400s naming them") {
    for (const std::string q : {"anatomy=manual", "anatomy=auto&rig=maya", "rig=mixamo", "anatomy=auto&map=%7B"}) {
      const auto r = post_model(http, kFarmer, "resolution=64&" + q);
      REQUIRE(r);
      INFO(q << ": " << r->body);
      CHECK(r->status == 400);
      CHECK(json::parse(r->body)["error"]["code"] == "bad_options");
    }
    const auto unknown =
        post_model(http, kFarmer,
                   "resolution=64&anatomy=auto&map=" +
                       httplib::detail::encode_query_param(R"({"aiw_joint_map": 1, "joints": {"head": "Kopf"}})"));
    REQUIRE(unknown);
    INFO(unknown->body);
    CHECK(unknown->status == 422);
    CHECK(unknown->body.find("Kopf") != std::string::npos);
  }
}
