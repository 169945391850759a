// Tests of the CPU anatomic distance (Eq. 1): Dijkstra against an independent brute force, and beta
// lengthening a constructed path exactly as Eq. 1 says.
#include <catch2/catch.hpp>
#include <random>

#include "core/error.hpp"
#include "cpu/anatomic_distance.hpp"
#include "test_meshes.hpp"

using namespace aiw;

namespace {

using test::on_border;
using test::unit_grid;

// Bellman-Ford style: relax every edge until nothing changes (independent of the heap order).
std::vector<uint32_t> brute_force(const DistanceProblem& p) {
  const TraversalGraph& g = *p.graph;
  std::vector<uint64_t> d(g.size(), UINT64_MAX);
  for (uint32_t s : p.sources[0]) d[s] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t u = 0; u < g.size(); ++u) {
      if (d[u] == UINT64_MAX) continue;
      const glm::ivec3 c = g.spec.coord(g.voxel_of_compact[u]);
      for (const auto& o : neighbor_offsets(p.neighbors)) {
        const glm::ivec3 n = c + o.offset;
        const int32_t v = g.compact_at(n);
        if (v < 0) continue;
        const uint64_t nd = d[u] + p.class_costs[0][g.muscle_class[v]][o.kind];
        if (nd < d[v]) d[v] = nd, changed = true;
      }
    }
  }
  std::vector<uint32_t> out(g.size());
  for (size_t i = 0; i < g.size(); ++i) out[i] = d[i] == UINT64_MAX ? kUnreached : uint32_t(d[i]);
  return out;
}

}  // namespace

TEST_CASE("anatomic distance: Dijkstra equals brute force on random grids with random muscles", "[distance]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 5 + trial % 5;
    const GridSpec g = unit_grid(n);
    std::vector<VoxelClass> cls(g.count());
    std::vector<uint64_t> masks(g.count());
    for (int64_t i = 0; i < g.count(); ++i) {
      cls[i] = (on_border(g, g.coord(i)) || rng() % 4 == 0)
                   ? VoxelClass::Exterior
                   : ((rng() % 2) ? VoxelClass::Interior : VoxelClass::Boundary);
    }
    for (auto& m : masks) m = rng() % 3 == 0 ? (rng() % 8) : 0;  // 3 muscles, overlapping
    MuscleClasses classes;
    const TraversalGraph graph = build_traversal_graph(g, cls, masks, classes);
    if (graph.size() == 0) continue;
    const std::vector<double> beta = {double(rng() % 3), 0.5 * double(rng() % 4), 1.25};
    for (int neighbors : {6, 26}) {
      DistanceProblem p;
      p.graph = &graph;
      p.neighbors = neighbors;
      p.class_costs = {class_step_costs(classes, beta)};
      p.sources.resize(1);
      for (int s = 0; s < 1 + trial % 3; ++s) p.sources[0].push_back(uint32_t(rng() % graph.size()));
      const auto fast = anatomic_distance_dijkstra(p);
      const auto slow = brute_force(p);
      INFO("trial " << trial << " neighbors " << neighbors);
      REQUIRE(fast == slow);
      p.sort_buckets_from_voxels = 0;  // the large-grid order of each bucket: the same field
      REQUIRE(anatomic_distance_dijkstra(p) == slow);
    }
  }
}

TEST_CASE("anatomic distance: beta lengthens a path through a muscle exactly as Eq. 1 says", "[distance]") {
  // A straight tube one voxel thick along x; voxels 4..7 lie in muscle 0.
  // (x = 1..12 inside a grid with an exterior border)
  const int n = 12;
  GridSpec g;
  g.dims = {n + 2, 3, 3};
  std::vector<VoxelClass> cls(g.count(), VoxelClass::Exterior);
  std::vector<uint64_t> masks(g.count(), 0);
  for (int x = 1; x <= n; ++x) {
    cls[g.index(x, 1, 1)] = VoxelClass::Interior;
    if (x >= 5 && x <= 8) masks[g.index(x, 1, 1)] = 1;
  }
  MuscleClasses classes;
  const TraversalGraph graph = build_traversal_graph(g, cls, masks, classes);
  for (double beta : {0.0, 1.0, 2.5}) {
    for (int neighbors : {6, 26}) {
      DistanceProblem p;
      p.graph = &graph;
      p.neighbors = neighbors;
      p.class_costs = {class_step_costs(classes, {beta})};
      p.sources = {{uint32_t(graph.compact_of(g.index(1, 1, 1)))}};
      const auto d = anatomic_distance_dijkstra(p);
      // 11 steps of w, 4 of which enter a muscle voxel and cost (1 + beta) w each
      const uint32_t expected = 7 * kDistanceUnits + 4 * uint32_t(std::llround(kDistanceUnits * (1.0 + beta)));
      CHECK(d[graph.compact_of(g.index(n, 1, 1))] == expected);
      CHECK(d[graph.compact_of(g.index(4, 1, 1))] == 3 * kDistanceUnits);
    }
  }
}

TEST_CASE("anatomic distance: overlapping muscles cost the largest beta of the bone", "[distance]") {
  MuscleClasses classes;
  classes.masks = {0, 0b011, 0b100};
  const auto costs = class_step_costs(classes, {0.5, 2.0, 1.0});
  CHECK(costs[0][0] == kDistanceUnits);
  CHECK(costs[1][0] == 3 * kDistanceUnits);
  CHECK(costs[2][0] == 2 * kDistanceUnits);
  CHECK(costs[0][1] == uint32_t(std::llround(kDistanceUnits * std::sqrt(2.0))));
  CHECK(costs[0][2] == uint32_t(std::llround(kDistanceUnits * std::sqrt(3.0))));
}

TEST_CASE("anatomic distance: exterior voxels are never crossed", "[distance]") {
  // Two tubes joined only through an exterior gap: the far tube is unreached.
  GridSpec g;
  g.dims = {11, 3, 3};
  std::vector<VoxelClass> cls(g.count(), VoxelClass::Exterior);
  for (int x = 1; x <= 9; ++x)
    if (x != 5) cls[g.index(x, 1, 1)] = VoxelClass::Boundary;
  MuscleClasses classes;
  const TraversalGraph graph = build_traversal_graph(g, cls, {}, classes);
  DistanceProblem p;
  p.graph = &graph;
  p.class_costs = {class_step_costs(classes, {})};
  p.sources = {{uint32_t(graph.compact_of(g.index(1, 1, 1)))}};
  const auto d = anatomic_distance_dijkstra(p);
  CHECK(d[graph.compact_of(g.index(4, 1, 1))] == 3 * kDistanceUnits);
  CHECK(d[graph.compact_of(g.index(6, 1, 1))] == kUnreached);
}

TEST_CASE("anatomic distance: a traversable voxel on the grid border is refused", "[distance]") {
  GridSpec g;
  g.dims = {4, 4, 4};
  std::vector<VoxelClass> cls(g.count(), VoxelClass::Exterior);
  cls[g.index(0, 2, 2)] = VoxelClass::Interior;
  MuscleClasses classes;
  CHECK_THROWS_AS(build_traversal_graph(g, cls, {}, classes), Error);
}

TEST_CASE("anatomic distance: a negative or NaN beta is refused", "[distance]") {
  CHECK_THROWS_AS(step_cost(0, -0.5), Error);
  CHECK_THROWS_AS(step_cost(0, std::nan("")), Error);
  CHECK_THROWS_AS(step_cost(0, 1e9), Error);
}
