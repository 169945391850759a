// The routes the web page needs beside the bind API (service/page_routes.hpp): the upload back
// (GET .../input), `aiw compare`'s figures of the upload's weights against the result's (GET
// .../compare, the same numbers as the CLI's `aiw compare --json`), and the limits (GET /v1/limits);
// on the embedded server and in the Redis mode.
#include <tiny_gltf.h>
#include <catch2/catch.hpp>

#include "service_fixture.hpp"

using namespace aiw::test;
using nlohmann::json;

namespace {

// (names of their own: service_fixture.hpp may name the bundled models too)
const std::string kWeighted = "khronos-CesiumMan/CesiumMan.glb";
const std::string kSmall = "khronos-RiggedSimple/RiggedSimple.glb";

std::string submit_and_wait(httplib::Client& http, const std::string& body, const std::string& query) {
  const auto r = http.Post(("/v1/binds?" + query).c_str(), body, "model/gltf-binary");
  REQUIRE(r);
  INFO(r->body);
  REQUIRE(r->status == 202);
  const std::string id = json::parse(r->body)["id"];
  REQUIRE(wait_final(http, id)["status"] == "done");
  return id;
}

// RiggedSimple without its JOINTS_0/WEIGHTS_0: a skinned mesh with no weights of its own, as a .glb.
std::string without_weights(const fs::path& dir) {
  tinygltf::TinyGLTF io;
  tinygltf::Model model;
  std::string err, warn;
  REQUIRE(io.LoadBinaryFromFile(&model, &err, &warn, bundled(kSmall)));
  for (auto& mesh : model.meshes)
    for (auto& prim : mesh.primitives) {
      prim.attributes.erase("JOINTS_0");
      prim.attributes.erase("WEIGHTS_0");
    }
  const fs::path out = dir / "no-weights.glb";
  REQUIRE(io.WriteGltfSceneToFile(&model, out.string(), true, true, false, true));
  return read_file(out);
}

}  // namespace

TEST_CASE("service: the page's routes: the upload back, compare figures as aiw compare's, limits", "[service]") {
  TempDir dir("aiw-svc-page");
  Server server(dir.path(), {"--jobs", "1", "--device", "cpu", "--max-resolution", "300", "-q"});
  httplib::Client http = server.client();
  const std::string upload = read_file(bundled(kWeighted));
  const std::string id = submit_and_wait(http, upload, "resolution=40&name=CesiumMan.glb");

  const auto input = http.Get(("/v1/binds/" + id + "/input").c_str());
  REQUIRE(input);
  REQUIRE(input->status == 200);
  CHECK(input->body == upload);

  // the CLI's figures of the same two files
  const auto result = http.Get(("/v1/binds/" + id + "/result").c_str());
  REQUIRE(result->status == 200);
  const fs::path a = dir.path() / "a.glb", b = dir.path() / "b.glb", scores = dir.path() / "scores.json";
  write_file(a, upload);
  write_file(b, result->body);
  const CommandResult cli = run_aiw("compare " + a.string() + " " + b.string() + " --json " + scores.string());
  INFO(cli.output);
  REQUIRE(cli.exit_code == 0);
  const json want = json::parse(read_file(scores));
  const auto compare = http.Get(("/v1/binds/" + id + "/compare").c_str());
  REQUIRE(compare);
  INFO(compare->body);
  REQUIRE(compare->status == 200);
  const json got = json::parse(compare->body);
  for (const char* key : {"deformation_rms", "deformation_p99", "weight_difference", "dominant_agreement", "vertices"})
    CHECK(got[key] == want[key]);
  CHECK(got["deformation_rms"].get<double>() > 0);
  CHECK(got["a"] == "CesiumMan.glb");

  // an upload without weights of its own has nothing to compare with
  const std::string bare = submit_and_wait(http, without_weights(dir.path()), "resolution=32");
  const auto none = http.Get(("/v1/binds/" + bare + "/compare").c_str());
  REQUIRE(none);
  CHECK(none->status == 404);
  CHECK(json_of(none)["error"]["code"] == "no_weights");

  const auto unknown = http.Get("/v1/binds/0123456789abcdef0123456789abcdef/compare");
  CHECK(unknown->status == 404);
  CHECK(http.Get("/v1/binds/not-an-id/input")->status == 404);

  const json limits = json_of(http.Get("/v1/limits"));
  CHECK(limits["max_resolution"] == 300);
  CHECK(limits["max_upload_mib"] == 256);
  CHECK(limits["options"]["resolution"] == json({{"default", 256}, {"min", 8}, {"max", 300}}));
  CHECK(limits["options"]["max-influences"]["default"] == 4);
}

TEST_CASE("service (redis): a done job's upload stays with its result for the page", "[service][redis]") {
  TempDir dir("aiw-redis-page");
  RedisServer redis(dir.path());
  Server api(dir.path(), {"--redis", redis.url(), "-q"}, "api");
  auto worker = start_worker(redis, dir.path(), "w0", {"--device", "cpu", "-q"});
  httplib::Client http = api.client();
  const std::string upload = read_file(bundled(kSmall));
  const std::string id = submit_and_wait(http, upload, "resolution=32");
  const auto input = http.Get(("/v1/binds/" + id + "/input").c_str());
  REQUIRE(input);
  REQUIRE(input->status == 200);
  CHECK(input->body == upload);
  const auto compare = http.Get(("/v1/binds/" + id + "/compare").c_str());
  REQUIRE(compare->status == 200);
  CHECK(json::parse(compare->body)["vertices"].get<int>() > 0);
}
