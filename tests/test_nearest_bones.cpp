// Tests of the K nearest bones per voxel (cpu/nearest_bones.hpp): the multi-label Dijkstra against the
// definition — every bone's whole Dijkstra field, then per voxel the K smallest (distance, bone) pairs —
// on random grids with random muscles, bones sharing and not sharing a metric, and ties; and the fast pruned
// per-bone solve (cpu/nearest_bones_pruned.hpp) against that reference, there and on every bundled model.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>

#include "core/error.hpp"
#include "cpu/nearest_bones.hpp"
#include "cpu/nearest_bones_pruned.hpp"
#include "cpu/pruning_order.hpp"
#include "test_bundled_problem.hpp"
#include "test_meshes.hpp"
#include "test_random_problem.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

using test::random_case;
using test::random_problem;
using test::RandomCase;

// The definition: per voxel, the K smallest (D_b(v), b) over every bone's whole field.
NearestBones by_definition(const DistanceProblem& p, int k) {
  const size_t nv = p.graph->size();
  std::vector<std::vector<uint32_t>> field;
  for (size_t b = 0; b < p.bones(); ++b) field.push_back(anatomic_distance_dijkstra(p, b));
  NearestBones out;
  out.k = k;
  out.distance.assign(nv * size_t(k), kUnreached);
  out.bone.assign(nv * size_t(k), kNoBone);
  for (size_t v = 0; v < nv; ++v) {
    std::vector<std::pair<uint32_t, uint16_t>> pairs;
    for (size_t b = 0; b < p.bones(); ++b)
      if (field[b][v] != kUnreached) pairs.emplace_back(field[b][v], uint16_t(b));
    std::sort(pairs.begin(), pairs.end());
    for (size_t s = 0; s < pairs.size() && s < size_t(k); ++s) {
      out.distance[v * size_t(k) + s] = pairs[s].first;
      out.bone[v * size_t(k) + s] = pairs[s].second;
    }
  }
  return out;
}

}  // namespace

TEST_CASE("nearest bones: the multi-label Dijkstra equals the K smallest of every bone's field (one metric)",
          "[distance][nearest]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const RandomCase c = random_case(rng, 6 + trial % 5);
    if (c.graph.size() < 2) continue;
    for (int neighbors : {6, 26}) {
      const DistanceProblem p = random_problem(rng, c, neighbors, 3 + trial % 9, 1);
      for (int k : {1, 2, 4, 8, 16}) {
        INFO("trial " << trial << " neighbors " << neighbors << " bones " << p.bones() << " k " << k);
        const NearestBones fast = nearest_bones(p, k, 1);
        const NearestBones slow = by_definition(p, k);
        REQUIRE(fast.distance == slow.distance);
        REQUIRE(fast.bone == slow.bone);
      }
    }
  }
}

TEST_CASE("nearest bones: bones with their own beta columns are solved per metric group and merged exactly",
          "[distance][nearest]") {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const RandomCase c = random_case(rng, 7 + trial % 4);
    if (c.graph.size() < 2) continue;
    const DistanceProblem p = random_problem(rng, c, 26, 4 + trial % 8, 2 + trial % 3);
    CHECK(bones_by_metric(p).size() == size_t(std::min<size_t>(p.bones(), size_t(2 + trial % 3))));
    for (int k : {1, 3, 5}) {
      INFO("trial " << trial << " bones " << p.bones() << " k " << k);
      for (int threads : {1, 2}) {
        const NearestBones fast = nearest_bones(p, k, threads);
        const NearestBones slow = by_definition(p, k);
        REQUIRE(fast.distance == slow.distance);
        REQUIRE(fast.bone == slow.bone);
      }
    }
  }
}

TEST_CASE("nearest bones: equal distances are broken by the lower bone index", "[distance][nearest]") {
  // A tube along x; bone 1 at x = 1 and bone 0 at x = 9, bone 2 at x = 9 too: voxel x = 5 is equidistant
  // from all three, and with K = 2 keeps bones 0 and 1.
  const int n = 11;
  GridSpec g;
  g.dims = {n, 3, 3};
  g.width = 1;
  std::vector<VoxelClass> cls(g.count(), VoxelClass::Exterior);
  for (int x = 1; x < n - 1; ++x) cls[g.index(x, 1, 1)] = VoxelClass::Interior;
  MuscleClasses classes;
  const TraversalGraph graph = build_traversal_graph(g, cls, {}, classes);
  DistanceProblem p;
  p.graph = &graph;
  p.class_costs.assign(3, class_step_costs(classes, {}));
  p.sources = {{uint32_t(graph.compact_of(g.index(9, 1, 1)))},
               {uint32_t(graph.compact_of(g.index(1, 1, 1)))},
               {uint32_t(graph.compact_of(g.index(9, 1, 1)))}};
  const NearestBones near = nearest_bones(p, 2, 1);
  const size_t mid = size_t(graph.compact_of(g.index(5, 1, 1))) * 2;
  CHECK(near.bone[mid] == 0);
  CHECK(near.bone[mid + 1] == 1);
  CHECK(near.distance[mid] == 4 * kDistanceUnits);
  CHECK(near.distance[mid + 1] == 4 * kDistanceUnits);
  const size_t left = size_t(graph.compact_of(g.index(2, 1, 1))) * 2;  // bone 1 first, then 0 (7 away)
  CHECK(near.bone[left] == 1);
  CHECK(near.bone[left + 1] == 0);
  CHECK(near.distance[left + 1] == 7 * kDistanceUnits);
}

TEST_CASE("nearest bones: a voxel that fewer than K bones reach keeps unreached slots", "[distance][nearest]") {
  std::mt19937 rng(5);
  const RandomCase c = random_case(rng, 8);
  DistanceProblem p = random_problem(rng, c, 26, 2, 1);
  const NearestBones near = nearest_bones(p, 4, 1);
  for (size_t v = 0; v < c.graph.size(); ++v) {
    CHECK(near.bone[v * 4 + 2] == kNoBone);
    CHECK(near.distance[v * 4 + 3] == kUnreached);
  }
}

TEST_CASE("nearest bones: bad inputs are refused", "[distance][nearest]") {
  std::mt19937 rng(3);
  const RandomCase c = random_case(rng, 6);
  DistanceProblem p = random_problem(rng, c, 26, 3, 2);
  CHECK_THROWS_AS(nearest_bones(p, 0, 1), Error);
  CHECK_THROWS_AS(nearest_bones_in_group(p, {0, 1}, 2), Error);  // two metrics in one group
  p.neighbors = 18;
  CHECK_THROWS_AS(nearest_bones(p, 2, 1), Error);
}

TEST_CASE("nearest bones: the pruned per-bone solve equals the multi-label reference on random grids",
          "[distance][nearest]") {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 30; ++trial) {
    const RandomCase c = random_case(rng, 6 + trial % 6);
    if (c.graph.size() < 2) continue;
    for (int neighbors : {6, 26}) {
      const DistanceProblem p = random_problem(rng, c, neighbors, 3 + trial % 13, 1 + trial % 3);
      for (int k : {1, 2, 4, 8}) {
        INFO("trial " << trial << " neighbors " << neighbors << " bones " << p.bones() << " k " << k);
        const NearestBones ref = nearest_bones(p, k, 1);
        for (int threads : {1, 2, 3}) {
          const NearestBones fast = nearest_bones_pruned(p, k, threads);
          REQUIRE(fast.distance == ref.distance);
          REQUIRE(fast.bone == ref.bone);
        }
      }
    }
  }
}

TEST_CASE("nearest bones: the pruned solve equals the reference on every bundled model", "[distance][nearest]") {
  int resolution = 40, metrics = 1;
  for (const auto& file : test::rigged_model_files()) {
    const auto bp = test::bundled_problem(file.string(), resolution, metrics);
    if (bp->problem.bones() == 0) continue;
    for (int k : {4, 8}) {
      INFO(file << " at " << resolution << ", " << bp->problem.bones() << " bones, " << metrics << " metrics, K " << k);
      const NearestBones ref = nearest_bones(bp->problem, k, 2);
      const NearestBones fast = nearest_bones_pruned(bp->problem, k, 2);
      REQUIRE(fast.distance == ref.distance);
      REQUIRE(fast.bone == ref.bone);
    }
    resolution = resolution >= 64 ? 40 : resolution + 8;
    metrics = metrics % 3 + 1;
  }
}

TEST_CASE("nearest bones: the pruning order is a permutation, bones without sources last", "[distance][nearest]") {
  std::mt19937 rng(9);
  const RandomCase c = random_case(rng, 10);
  DistanceProblem p = random_problem(rng, c, 26, 9, 1);
  p.sources[4].clear();  // a bone with no source goes last
  std::vector<uint32_t> group(9);
  for (uint32_t b = 0; b < 9; ++b) group[b] = b;
  std::vector<uint32_t> order = pruning_order(p, group, 3);
  CHECK(order.back() == 4);
  std::sort(order.begin(), order.end());
  CHECK(order == group);
}

TEST_CASE("nearest bones: the pruning order follows the body's volume, not the bones' middle", "[distance][nearest]") {
  // A thick block (x 1..20, 5 x 5 voxels across) with a thin tail (x 21..40, one voxel), and four bones on
  // the axis at x = 5, 15, 25, 35 (group positions 0..3): their centres' middle is x = 20, but most voxels
  // lie in the block.
  const GridSpec grid = test::unit_grid(glm::ivec3(42, 7, 7));
  std::vector<VoxelClass> cls(size_t(grid.count()), VoxelClass::Exterior);
  for (int64_t i = 0; i < grid.count(); ++i) {
    const glm::ivec3 c = grid.coord(i);
    const bool block = c.x >= 1 && c.x <= 20 && c.y >= 1 && c.y <= 5 && c.z >= 1 && c.z <= 5;
    const bool tail = c.x >= 21 && c.x <= 40 && c.y == 3 && c.z == 3;
    if (block || tail) cls[size_t(i)] = VoxelClass::Interior;
  }
  MuscleClasses classes;
  const TraversalGraph g = build_traversal_graph(grid, cls, {}, classes);
  DistanceProblem p;
  p.graph = &g;
  p.neighbors = 26;
  for (int x : {5, 15, 25, 35}) {
    p.class_costs.push_back(class_step_costs(classes, {0.0}));
    p.sources.push_back({uint32_t(g.compact_in_grid({x, 3, 3}))});
  }
  const std::vector<uint32_t> group = {0, 1, 2, 3};
  // K = 1: first the bone nearest most of the body (x = 15), then the one that brings the most voxels'
  // nearest closer: x = 5, in the block (by the middle of the bones it would be x = 25).
  const std::vector<uint32_t> order = pruning_order(p, group, 1);
  REQUIRE(order.size() == 4);
  CHECK(order[0] == 1);
  CHECK(order[1] == 0);
  CHECK(pruning_order(p, group, 1) == order);  // deterministic
  // With K = 2 the first two are the two nearest the whole body: the same two.
  const std::vector<uint32_t> order2 = pruning_order(p, group, 2);
  CHECK(std::vector<uint32_t>(order2.begin(), order2.begin() + 2) == std::vector<uint32_t>{1, 0});
}

TEST_CASE("nearest bones: the pruned solve read at some voxels equals the full rows there, with the same counts",
          "[distance][nearest]") {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 8; ++trial) {
    const RandomCase c = random_case(rng, 8 + trial % 4);
    if (c.graph.size() < 2) continue;
    const DistanceProblem p = random_problem(rng, c, 26, 6 + trial, 1 + trial % 3);
    const int k = 2 + trial % 3;
    const NearestBones full = nearest_bones_pruned(p, k, 2);
    std::vector<int32_t> at;
    for (int i = 0; i < 60; ++i) at.push_back(i % 5 == 0 ? -1 : int32_t(rng() % c.graph.size()));
    std::vector<int64_t> reached;
    const NearestBones part = nearest_bones_pruned_at(p, k, 2, at, reached);
    std::vector<int64_t> counted(p.bones(), 0);
    for (uint16_t b : full.bone)
      if (b != kNoBone) ++counted[b];
    INFO("trial " << trial << " k " << k);
    if (bones_by_metric(p).size() == 1) CHECK(reached == counted);  // else counted per metric group
    for (size_t v = 0; v < at.size(); ++v)
      for (size_t s = 0; s < size_t(k); ++s) {
        const size_t i = v * size_t(k) + s, j = size_t(std::max(0, at[v])) * size_t(k) + s;
        REQUIRE(part.bone[i] == (at[v] < 0 ? kNoBone : full.bone[j]));
        REQUIRE(part.distance[i] == (at[v] < 0 ? kUnreached : full.distance[j]));
      }
  }
}
