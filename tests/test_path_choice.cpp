// Tests of the path --device auto takes (pipeline/path_choice.hpp) and of --candidates in a whole bind:
// K at least the bone count gives exactly the all-bones output, K below --max-influences is refused, and
// the Vulkan path binds K below the bone count with the CPU's exact output (and --verify proves it).
#include <catch2/catch.hpp>

#include "core/error.hpp"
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

TEST_CASE("path choice: on a CPU Vulkan device auto takes the CPU below the crossover and the device past it",
          "[path][gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  REQUIRE(ctx->info().type == "CPU");  // the tests' device is lavapipe
  const PathChoice small = choose_path(cesium(), 64, ctx, false);
  CHECK_FALSE(small.gpu);
  CHECK(small.reason.find("crossover") != std::string::npos);
  CHECK(small.reason.find("--device gpu forces it") != std::string::npos);
  const PathChoice large = choose_path(cesium(), 2048, ctx, false);  // far past 10 M voxels
  CHECK(large.gpu);
  CHECK(choose_path(cesium(), 64, ctx, true).gpu);  // --device gpu / --verify
  const PathChoice cpu_only = choose_path(cesium(), 2048, ctx, false, "an option runs on the CPU only");
  CHECK_FALSE(cpu_only.gpu);
  CHECK(cpu_only.reason.find("an option runs on the CPU only") != std::string::npos);
  // the heat weights from the K nearest bones: the CPU up to the larger crossover (CesiumMan at 420: 11.8 M voxels)
  CHECK(choose_path(cesium(), 420, ctx, false).gpu);
  const PathChoice nearest = choose_path(cesium(), 420, ctx, false, {}, kLavapipeCrossoverVoxelsNearest);
  INFO(nearest.reason);
  CHECK_FALSE(nearest.gpu);
  CHECK(nearest.reason.find("16.0 M for the K nearest bones") != std::string::npos);
  CHECK(choose_path(cesium(), 512, ctx, false, {}, kLavapipeCrossoverVoxelsNearest).gpu);  // 22 M voxels
  // and a bind takes that crossover when its heat weights use the K nearest (CesiumMan: 19 joints, K = 4)
  BindOptions opt;
  opt.resolution = 48;
  opt.gpu = ctx;
  opt.auto_path = true;
  Progress quiet(false);
  const BindResult heat = bind(cesium(), nullptr, opt, quiet);
  CHECK_THAT(heat.report["path"]["reason"].get<std::string>(), Catch::Contains("for the K nearest bones"));
  opt.weights.method = WeightMethod::Eq2;
  const BindResult eq2 = bind(cesium(), nullptr, opt, quiet);
  CHECK_THAT(eq2.report["path"]["reason"].get<std::string>(), !Catch::Contains("for the K nearest bones"));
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
