// Tests of the bind report (src/pipeline/report.cpp) against its documented schema (docs/report.md):
// every field a bind writes is documented there, on both backends, with and without anatomy; and of the
// backend seam (src/pipeline/backend.hpp): one choice, made from the options.
#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/backend.hpp"
#include "pipeline/bind.hpp"
#include "test_gpu_context.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

std::string report_doc() {
  std::ifstream f(std::string(AIW_SOURCE_DIR) + "/docs/report.md");
  REQUIRE(f.good());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every key of `obj` (recursively into objects and arrays of objects, except under `free_keys`, whose
// keys are data: stage names) must appear in the schema as `key`.
void check_documented(const nlohmann::json& obj, const std::string& doc, const std::string& where,
                      const std::set<std::string>& free_keys = {"device_ms"}) {
  if (obj.is_array()) {
    for (const auto& e : obj) check_documented(e, doc, where + "[]", free_keys);
    return;
  }
  if (!obj.is_object()) return;
  for (const auto& [key, value] : obj.items()) {
    INFO(where << "." << key);
    CHECK(doc.find("`" + key + "`") != std::string::npos);
    if (!free_keys.count(key)) check_documented(value, doc, where + "." + key, free_keys);
  }
}

}  // namespace

TEST_CASE("report: every field of a CPU bind is in docs/report.md, GVB and AIW", "[report]") {
  const std::string doc = report_doc();
  const std::string ex = std::string(AIW_SOURCE_DIR) + "/examples/shoulder/";
  const GltfDocument gltf = load_gltf(ex + "shoulder.glb");
  const Anatomy anatomy = load_anatomy(ex + "shoulder.anatomy.json", gltf);
  BindOptions opt;
  opt.resolution = 32;
  Progress quiet(false);
  for (const Anatomy* a : {static_cast<const Anatomy*>(nullptr), &anatomy}) {
    const BindResult r = bind(gltf, a, opt, quiet);
    check_documented(r.report, doc, "report");
    REQUIRE(r.report["skins"].size() == 1);
    const nlohmann::json& skin = r.report["skins"][0];
    CHECK(skin.contains("muscles") == (a != nullptr));
    CHECK(!skin.contains("device_ms"));  // CPU path
    CHECK(skin["distance"]["path"] == "cpu");
    CHECK(r.report["mode"] == (a ? "AIW" : "GVB"));
    CHECK(r.report["options"]["weights"] == (a ? "eq2" : "heat"));  // --weights auto
  }
}

TEST_CASE("report: the Vulkan and verifying paths document their fields too and agree with the CPU", "[report][gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const std::string doc = report_doc();
  const GltfDocument gltf = load_gltf(test::data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string());
  BindOptions opt;
  opt.resolution = 48;
  Progress quiet(false);
  const BindResult cpu = bind(gltf, nullptr, opt, quiet);
  opt.gpu = ctx;
  for (bool verify : {false, true}) {
    opt.verify = verify;
    const BindResult r = bind(gltf, nullptr, opt, quiet);
    check_documented(r.report, doc, "report");
    const nlohmann::json& skin = r.report["skins"][0];
    CHECK(skin.contains("device_ms"));
    CHECK(skin["distance"]["path"] == (verify ? "cpu" : "gpu"));
    CHECK(skin["voxels"] == cpu.report["skins"][0]["voxels"]);
    CHECK(skin["joints"] == cpu.report["skins"][0]["joints"]);
    REQUIRE(r.influences.size() == cpu.influences.size());
    for (size_t p = 0; p < r.influences.size(); ++p) {
      CHECK(r.influences[p].joints == cpu.influences[p].joints);
      CHECK(r.influences[p].weights == cpu.influences[p].weights);
    }
  }
}

TEST_CASE("backend: the options choose the path, once", "[report]") {
  CHECK_FALSE(make_backend(nullptr, false, 1)->on_device());
  CHECK_FALSE(
      make_backend(nullptr, true, 1)->on_device());  // --verify without a device: the CPU (the command refuses it)
  const auto cpu = make_cpu_backend(2);
  TriMesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}};
  tri.triangles = {{0, 1, 2}};
  cpu->check_fits(tri, 2048, 8);  // the CPU has no device limit
}
