// Tests of the path --device auto takes (pipeline/path_choice.hpp) and of --candidates in a whole bind:
// K at least the bone count gives exactly the all-bones output, K below --max-influences is refused, and
// the Vulkan path binds K below the bone count with the CPU's exact output (and --verify proves it).
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/bind.hpp"
#include "pipeline/path_choice.hpp"
#include "test_gpu_context.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

const GltfDocument& cesium() {
  static const GltfDocument doc = load_gltf(test::data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string());
  return doc;
}

}  // namespace

TEST_CASE("path choice: no device is the CPU, and forced or an option that needs the CPU say so", "[path]") {
  CHECK_FALSE(choose_path(cesium(), 256, nullptr, false).gpu);
  CHECK_FALSE(choose_path(cesium(), 256, nullptr, true).gpu);
}

TEST_CASE(
    "path choice: on a CPU Vulkan device auto takes the CPU for the K nearest bones and for anatomy, and for every "
    "bone's field below the crossover",
    "[path][gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  REQUIRE(ctx->info().type == "CPU");  // the tests' device is lavapipe
  const PathChoice small = choose_path(cesium(), 64, ctx, false);
  CHECK_FALSE(small.gpu);
  CHECK(small.reason.find("crossover") != std::string::npos);
  CHECK(small.reason.find("--device gpu forces it") != std::string::npos);
  // every bone's field: the CPU up to the crossover (CesiumMan at 560: 28.0 M voxels, at 600: 34.4 M)
  const PathChoice below = choose_path(cesium(), 560, ctx, false);
  INFO(below.reason);
  CHECK_FALSE(below.gpu);
  CHECK(below.reason.find("32.0 M for every bone's field") != std::string::npos);
  const PathChoice large = choose_path(cesium(), 600, ctx, false);
  CHECK(large.gpu);
  CHECK(choose_path(cesium(), 64, ctx, true).gpu);  // --device gpu / --verify
  const PathChoice cpu_only = choose_path(cesium(), 2048, ctx, false, "an option runs on the CPU only");
  CHECK_FALSE(cpu_only.gpu);
  CHECK(cpu_only.reason.find("an option runs on the CPU only") != std::string::npos);
  // the K nearest bones and anatomy: the CPU at any size
  for (const LavapipeCrossover& c : {kLavapipeNearest, kLavapipeAnatomy}) {
    const PathChoice never = choose_path(cesium(), 2048, ctx, false, {}, c);
    INFO(never.reason);
    CHECK_FALSE(never.gpu);
    CHECK(never.reason.find(std::string("faster for ") + c.what + " on every grid measured") != std::string::npos);
    CHECK(choose_path(cesium(), 2048, ctx, true, {}, c).gpu);
  }
  // and a bind takes the crossover of what it solves: CesiumMan's 19 joints, heat weights: K = 4
  BindOptions opt;
  opt.resolution = 48;
  opt.gpu = ctx;
  opt.auto_path = true;
  Progress quiet(false);
  const BindResult heat = bind(cesium(), nullptr, opt, quiet);
  CHECK_FALSE(heat.on_device);
  CHECK_THAT(heat.report["path"]["reason"].get<std::string>(), Catch::Contains("for the K nearest bones"));
  opt.weights.method = WeightMethod::Eq2;  // Eq. 2 below 56 bones: every bone's field
  const BindResult eq2 = bind(cesium(), nullptr, opt, quiet);
  CHECK_THAT(eq2.report["path"]["reason"].get<std::string>(), Catch::Contains("for every bone's field"));
  opt.candidates = 8;  // Eq. 2 from the 8 nearest
  const BindResult eq2k = bind(cesium(), nullptr, opt, quiet);
  CHECK_THAT(eq2k.report["path"]["reason"].get<std::string>(), Catch::Contains("for the K nearest bones"));
  const std::string ex = std::string(AIW_SOURCE_DIR) + "/examples/shoulder/";
  const GltfDocument shoulder = load_gltf(ex + "shoulder.glb");
  const Anatomy anatomy = load_anatomy(ex + "shoulder.anatomy.json", shoulder);
  BindOptions aiw;
  aiw.resolution = 32;
  aiw.gpu = ctx;
  aiw.auto_path = true;
  const BindResult with_anatomy = bind(shoulder, &anatomy, aiw, quiet);
  CHECK_FALSE(with_anatomy.on_device);
  CHECK_THAT(with_anatomy.report["path"]["reason"].get<std::string>(), Catch::Contains("for a bind with anatomy"));
}

TEST_CASE("candidates: K at least the bone count binds exactly like every bone, and K below 4 influences is refused",
          "[path][nearest]") {
  BindOptions opt;
  opt.resolution = 48;
  Progress quiet(false);
  const BindResult all = bind(cesium(), nullptr, opt, quiet);
  opt.candidates = 64;
  const BindResult k = bind(cesium(), nullptr, opt, quiet);
  REQUIRE(k.influences.size() == all.influences.size());
  for (size_t p = 0; p < all.influences.size(); ++p) {
    CHECK(k.influences[p].joints == all.influences[p].joints);
    CHECK(k.influences[p].weights == all.influences[p].weights);
  }
  opt.candidates = 8;  // 19 bones: the K-nearest solve
  const BindResult k8 = bind(cesium(), nullptr, opt, quiet);
  CHECK(k8.report["skins"][0]["distance"]["candidates"] == 8);
  CHECK(k8.report["options"]["candidates"] == 8);
  opt.candidates = 3;
  CHECK_THROWS_AS(bind(cesium(), nullptr, opt, quiet), Error);
}

TEST_CASE("candidates: the Vulkan path binds K below the bone count, byte-identical to the CPU, --verify passes",
          "[path][gpu][nearest]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  BindOptions opt;
  opt.resolution = 32;
  opt.candidates = 4;
  Progress quiet(false);
  const BindResult cpu = bind(cesium(), nullptr, opt, quiet);
  opt.gpu = ctx;
  opt.auto_path = false;
  const BindResult gpu = bind(cesium(), nullptr, opt, quiet);
  CHECK(gpu.on_device);
  CHECK(gpu.report["skins"][0]["distance"]["path"] == "gpu");
  CHECK(gpu.report["skins"][0]["distance"]["candidates"] == 4);
  opt.verify = true;
  const BindResult verified = bind(cesium(), nullptr, opt, quiet);
  CHECK(verified.report["skins"][0]["distance"]["verified"].is_string());
  REQUIRE(gpu.influences.size() == cpu.influences.size());
  for (size_t p = 0; p < cpu.influences.size(); ++p) {
    CHECK(gpu.influences[p].joints == cpu.influences[p].joints);
    CHECK(gpu.influences[p].weights == cpu.influences[p].weights);
    CHECK(verified.influences[p].weights == cpu.influences[p].weights);
  }
}

TEST_CASE(
    "candidates: auto takes the 4 nearest from 16 bones with the heat weights, the 8 nearest from 56 with "
    "Eq. 2, every bone below, and the report says why",
    "[candidates]") {
  CHECK(choose_candidates(kCandidatesAuto, 15, 4, 1, true).k == 0);
  CHECK(choose_candidates(kCandidatesAuto, 16, 4, 1, true).k == 4);
  CHECK(choose_candidates(kCandidatesAuto, 48, 6, 1, true).k == 6);  // never below --max-influences
  CHECK(choose_candidates(kCandidatesAuto, 48, 4, 2, true).k == 0);  // different joint sets
  CHECK_THAT(choose_candidates(kCandidatesAuto, 48, 4, 1, true).reason,
             Catch::Contains("heat weights") && Catch::Contains("48 bones, at least 16"));
  CHECK(choose_candidates(kCandidatesAuto, 55, 4).k == 0);
  CHECK(choose_candidates(kCandidatesAuto, 56, 4).k == 8);
  CHECK(choose_candidates(kCandidatesAuto, 80, 8).k == 8);
  CHECK(choose_candidates(kCandidatesAuto, 4, 4).k == 0);
  CHECK(choose_candidates(0, 80, 4).k == 0);
  CHECK(choose_candidates(12, 80, 4).k == 12);
  CHECK(choose_candidates(12, 12, 4).k == 0);  // K not below the bones: every bone's field
  // skins with different joint sets: a vertex may take only its own skin's bones, so every bone's field
  CHECK(choose_candidates(kCandidatesAuto, 80, 4, 2).k == 0);
  CHECK(choose_candidates(12, 80, 4, 2).k == 0);
  CHECK_THAT(choose_candidates(kCandidatesAuto, 48, 4).reason, Catch::Contains("48 bones, fewer than 56"));
  BindOptions opt;  // the default: auto
  opt.resolution = 48;
  Progress quiet(false);
  const BindResult r = bind(cesium(), nullptr, opt, quiet);  // 19 bones, the heat weights: K = 4
  CHECK(r.report["options"]["candidates"] == "auto");
  CHECK(r.report["skins"][0]["distance"]["candidates"] == 4);
  CHECK_THAT(r.report["skins"][0]["distance"]["candidates_reason"].get<std::string>(),
             Catch::Contains("heat weights") && Catch::Contains("the 4 nearest bones per voxel"));
  opt.candidates = 0;  // and the same weights as every bone's field
  const BindResult every = bind(cesium(), nullptr, opt, quiet);
  REQUIRE(every.influences.size() == r.influences.size());
  for (size_t p = 0; p < r.influences.size(); ++p) {
    CHECK(r.influences[p].joints == every.influences[p].joints);
    CHECK(r.influences[p].weights == every.influences[p].weights);
  }
  opt.candidates = kCandidatesAuto;  // Eq. 2: every bone's field below 56 bones
  opt.weights.method = WeightMethod::Eq2;
  const BindResult eq2 = bind(cesium(), nullptr, opt, quiet);
  CHECK(eq2.report["skins"][0]["distance"]["candidates"] == 0);
  CHECK_THAT(eq2.report["skins"][0]["distance"]["candidates_reason"].get<std::string>(),
             Catch::Contains("every bone's field"));
}
