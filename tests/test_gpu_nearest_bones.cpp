// Tests of the K nearest bones per voxel on the GPU (gpu/nearest_bones_gpu.hpp): the pruned brick
// relaxation with its label rows against the CPU reference (cpu/nearest_bones.hpp), exactly (==), on random
// grids with random muscles and several metric groups (AIW), on every bundled model, with small device groups,
// and the sampled read against the full rows.
#include <catch2/catch.hpp>
#include <random>

#include "core/error.hpp"
#include "cpu/nearest_bones.hpp"
#include "gpu/nearest_bones_gpu.hpp"
#include "test_bundled_problem.hpp"
#include "test_gpu_context.hpp"
#include "test_random_problem.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

void require_same(const NearestBones& gpu, const NearestBones& cpu) {
  REQUIRE(gpu.k == cpu.k);
  REQUIRE(gpu.bone == cpu.bone);
  REQUIRE(gpu.distance == cpu.distance);
}

}  // namespace

TEST_CASE("gpu nearest bones: equal the CPU reference on random grids, one or several metrics", "[gpu][nearest]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(77);
  for (int trial = 0; trial < 16; ++trial) {
    const test::RandomCase c = test::random_case(rng, 8 + trial % 9);
    if (c.graph.size() < 2) continue;
    const int neighbors = trial % 3 == 2 ? 6 : 26;
    DistanceProblem p = test::random_problem(rng, c, neighbors, 5 + trial % 11, 1 + trial % 3);
    for (int k : {1, 3, 4, 8, 9}) {  // 8: the most the merge keeps in registers; 9: the row in memory
      p.candidates = k;
      INFO("trial " << trial << " neighbors " << neighbors << " bones " << p.bones() << " k " << k);
      GpuDistanceOptions opt;
      opt.bones_per_group = uint32_t(1 + trial % 4);  // groups smaller than K too: pruning within a metric
      GpuDistanceStats stats;
      require_same(nearest_bones_gpu(*ctx, p, &stats, opt), nearest_bones(p, k, 1));
      CHECK(stats.bone_groups >= 1);
    }
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu nearest bones: equal the CPU reference on every bundled model", "[gpu][nearest]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  int resolution = 40, metrics = 1;
  for (const auto& file : test::rigged_model_files()) {
    auto bp = test::bundled_problem(file.string(), resolution, metrics);
    if (bp->problem.bones() < 2) continue;
    bp->problem.candidates = 8;
    INFO(file << " at " << resolution << ", " << bp->problem.bones() << " bones, " << metrics << " metrics");
    require_same(nearest_bones_gpu(*ctx, bp->problem), nearest_bones(bp->problem, 8, 2));
    resolution = resolution >= 64 ? 40 : resolution + 8;
    metrics = metrics % 3 + 1;
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu nearest bones: the sampled read equals the full rows at the sampled voxels", "[gpu][nearest]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(8);
  const test::RandomCase c = test::random_case(rng, 14);
  DistanceProblem p = test::random_problem(rng, c, 26, 12, 2);
  p.candidates = 5;
  const NearestBones full = nearest_bones_gpu(*ctx, p);
  std::vector<int32_t> sample;
  for (int i = 0; i < 300; ++i) sample.push_back(i % 7 == 0 ? -1 : int32_t(rng() % c.graph.size()));
  const NearestBones read = nearest_bones_gpu_sampled(*ctx, p, sample);
  REQUIRE(read.distance.size() == sample.size() * 5);
  for (size_t v = 0; v < sample.size(); ++v)
    for (size_t s = 0; s < 5; ++s) {
      const size_t i = v * 5 + s;
      if (sample[v] < 0) {
        CHECK(read.bone[i] == kNoBone);
        continue;
      }
      const size_t j = size_t(sample[v]) * 5 + s;
      CHECK(read.bone[i] == full.bone[j]);
      CHECK(read.distance[i] == full.distance[j]);
    }
  p.candidates = int(kMaxCandidatesGpu) + 1;
  CHECK_THROWS_AS(nearest_bones_gpu(*ctx, p), Error);
}

TEST_CASE("gpu nearest bones: label rows bound in chunks of voxels give the same labels", "[gpu][nearest]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(31);
  const test::RandomCase c = test::random_case(rng, 20);
  REQUIRE(c.graph.size() > 3 * 1024);  // at least four chunks of 1024 voxels
  DistanceProblem p = test::random_problem(rng, c, 26, 14, 2);
  p.candidates = 6;
  GpuDistanceOptions chunked;
  chunked.label_chunk_voxels = 1024;
  const NearestBones ref = nearest_bones(p, 6, 2);
  require_same(nearest_bones_gpu(*ctx, p, nullptr, chunked), ref);
  std::vector<int32_t> sample;
  for (int i = 0; i < 500; ++i) sample.push_back(i % 9 == 0 ? -1 : int32_t(rng() % c.graph.size()));
  const NearestBones read = nearest_bones_gpu_sampled(*ctx, p, sample, nullptr, chunked);
  for (size_t v = 0; v < sample.size(); ++v)
    for (size_t s = 0; s < 6; ++s) {
      const size_t i = v * 6 + s, j = size_t(std::max(0, sample[v])) * 6 + s;
      CHECK(read.bone[i] == (sample[v] < 0 ? kNoBone : ref.bone[j]));
      CHECK(read.distance[i] == (sample[v] < 0 ? kUnreached : ref.distance[j]));
    }
  test::check_validation_clean(*ctx);
}
