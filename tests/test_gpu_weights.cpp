// Eq. 2 and the top-K selection on the Vulkan device against the CPU reference: equal bit for bit.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "cpu/anatomic_distance.hpp"
#include "gpu/weights_gpu.hpp"
#include "test_gpu_context.hpp"

using namespace aiw;

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, 4) == 0; }

void require_equal(const std::vector<VertexWeights>& gpu, const std::vector<VertexWeights>& cpu) {
  REQUIRE(gpu.size() == cpu.size());
  for (size_t v = 0; v < cpu.size(); ++v) {
    INFO("vertex " << v);
    REQUIRE(gpu[v].count == cpu[v].count);
    for (int i = 0; i < cpu[v].count; ++i) {
      REQUIRE(gpu[v].bone[i] == cpu[v].bone[i]);
      REQUIRE(same_bits(gpu[v].weight[i], cpu[v].weight[i]));
    }
  }
}

}  // namespace

TEST_CASE("gpu weights: equal the CPU weights bit for bit on random distances", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    const int bones = 1 + int(rng() % 40);
    const size_t vertices = 500 + rng() % 1500;
    std::vector<uint32_t> d(vertices * size_t(bones));
    std::vector<double> offsets(vertices);
    for (auto& o : offsets) o = std::uniform_real_distribution<double>(0.0, 0.87)(rng);
    for (size_t v = 0; v < vertices; ++v) {
      for (int b = 0; b < bones; ++b) {
        const uint32_t r = rng() % 10;
        // unreached, ties (equal distances), a source voxel (0), near and far
        d[v * bones + b] = r == 0   ? kUnreached
                           : r == 1 ? 3 * kDistanceUnits
                           : r == 2 ? 0
                                    : rng() % (200 * kDistanceUnits);
      }
      d[v * bones + rng() % bones] = rng() % (50 * kDistanceUnits);  // every vertex reached by someone
    }
    WeightOptions o;
    o.alpha = std::vector<double>{0.0, 0.3, 0.7, 1.0}[trial % 4];
    o.max_influences = 1 + trial % 8;
    o.prune = std::vector<double>{0.0, 0.05, 0.1, 0.3}[trial % 4];
    INFO("trial " << trial << " bones " << bones << " K " << o.max_influences);
    require_equal(weights_from_distances_gpu(*ctx, d, offsets, bones, o),
                  weights_from_fixed_point(d, offsets, bones, o));
    // the weight of bones beyond the --candidates rows (pipeline/candidate_tail.hpp) enters both prunes alike
    std::vector<double> tail(vertices);
    for (auto& t : tail) t = rng() % 3 == 0 ? 0.0 : std::uniform_real_distribution<double>(0.0, 1e-3)(rng);
    require_equal(weights_from_distances_gpu(*ctx, d, offsets, bones, o, nullptr, tail),
                  weights_from_fixed_point(d, offsets, bones, o, tail));
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu weights: a vertex no bone reaches is the same error as on the CPU", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const std::vector<uint32_t> d = {kDistanceUnits, kUnreached, kUnreached, kUnreached};
  CHECK_THROWS_WITH(weights_from_distances_gpu(*ctx, d, {0.1, 0.2}, 2, WeightOptions{}),
                    Catch::Contains("1 vertices are reached by no bone (first: 1)"));
  CHECK_THROWS_WITH(weights_from_fixed_point(d, {0.1, 0.2}, 2, WeightOptions{}),
                    Catch::Contains("1 vertices are reached by no bone (first: 1)"));
  test::check_validation_clean(*ctx);
}
