// Tests of the GPU anatomic distance (src/gpu/anatomic_distance_gpu.hpp) against its CPU twin, Dijkstra
// (src/cpu/anatomic_distance.hpp): every voxel must be equal (==), on random grids and muscles, on
// mazes whose shortest paths wind through many bricks, and on a snake long enough that any shader
// walking it in one invocation would cross lavapipe's 65,535-iteration loop cut. Validation on.
#include <catch2/catch.hpp>

#include <random>

#include "core/error.hpp"
#include "cpu/anatomic_distance.hpp"
#include "gpu/anatomic_distance_gpu.hpp"
#include "test_gpu_context.hpp"
#include "test_meshes.hpp"

using namespace aiw;

namespace {

using Costs = std::vector<std::array<uint32_t, 3>>;

struct Scene {
  GridSpec spec;
  std::vector<VoxelClass> cls;
  std::vector<uint64_t> muscles;
  MuscleClasses classes;
  TraversalGraph graph;
};

using test::on_border;
using test::unit_grid;

// Muscles: per voxel at random (overlapping, so most bricks mix classes), or in two slabs (whole
// bricks of one muscle class other than 0).
void finish(Scene& s, std::mt19937& rng, int muscles) {
  s.muscles.assign(s.cls.size(), 0);
  const bool slabs = rng() % 2 == 0;
  for (int64_t i = 0; i < s.spec.count() && muscles > 0; ++i) {
    const glm::ivec3 c = s.spec.coord(i);
    if (slabs)
      s.muscles[i] = c.x < s.spec.dims.x / 2 ? 1 : (c.z > s.spec.dims.z / 2 ? uint64_t(1) << (muscles - 1) : 0);
    else
      s.muscles[i] = rng() % 3 == 0 ? (rng() % (uint64_t(1) << muscles)) : 0;
  }
  s.graph = build_traversal_graph(s.spec, s.cls, s.muscles, s.classes);
}

// Every interior voxel traversable with probability `density`.
Scene random_density(std::mt19937& rng, int n, double density, int muscles) {
  Scene s;
  s.spec = unit_grid(n);
  s.cls.assign(s.spec.count(), VoxelClass::Exterior);
  std::bernoulli_distribution keep(density);
  for (int64_t i = 0; i < s.spec.count(); ++i)
    if (!on_border(s.spec, s.spec.coord(i)) && keep(rng))
      s.cls[i] = rng() % 2 ? VoxelClass::Interior : VoxelClass::Boundary;
  finish(s, rng, muscles);
  return s;
}

// Random walks carving 1-voxel-wide tubes.
Scene random_tubes(std::mt19937& rng, int n, int walkers, int steps, int muscles) {
  Scene s;
  s.spec = unit_grid(n);
  s.cls.assign(s.spec.count(), VoxelClass::Exterior);
  for (int w = 0; w < walkers; ++w) {
    glm::ivec3 p(1 + int(rng() % (n - 2)), 1 + int(rng() % (n - 2)), 1 + int(rng() % (n - 2)));
    for (int k = 0; k < steps; ++k) {
      s.cls[s.spec.index(p.x, p.y, p.z)] = VoxelClass::Interior;
      glm::ivec3 q = p;
      q[rng() % 3] += rng() % 2 ? 1 : -1;
      if (!on_border(s.spec, q)) p = q;
    }
  }
  finish(s, rng, muscles);
  return s;
}

// A 1-voxel-wide snake filling the grid: along x in every other row, rows joined at alternating
// ends, layers (every other z) joined at the end of their last row. One path through everything.
Scene snake(int n, std::mt19937& rng, int muscles) {
  Scene s;
  s.spec = unit_grid(n);
  s.cls.assign(s.spec.count(), VoxelClass::Exterior);
  auto set = [&](int x, int y, int z) { s.cls[s.spec.index(x, y, z)] = VoxelClass::Interior; };
  const int lo = 1, hi = n - 2;
  bool forward_y = true;
  int row = 0;
  for (int z = lo; z <= hi; z += 2) {
    std::vector<int> ys;
    for (int y = lo; y <= hi; y += 2) ys.push_back(y);
    if (!forward_y) std::reverse(ys.begin(), ys.end());
    for (size_t r = 0; r < ys.size(); ++r, ++row) {
      const int y = ys[r];
      for (int x = lo; x <= hi; ++x) set(x, y, z);
      const int end_x = row % 2 == 0 ? hi : lo;  // rows alternate direction
      if (r + 1 < ys.size())
        set(end_x, (y + ys[r + 1]) / 2, z);  // join to the next row
      else if (z + 2 <= hi)
        set(end_x, y, z + 1);  // join to the next layer
    }
    forward_y = !forward_y;
  }
  finish(s, rng, muscles);
  return s;
}

// Walls in every other x-layer with one hole each, at alternating corners: paths zig-zag across
// the whole cross-section between layers (a maze that forces long paths through many bricks).
Scene zigzag_walls(std::mt19937& rng, int n, int muscles) {
  Scene s;
  s.spec = unit_grid(n);
  s.cls.assign(s.spec.count(), VoxelClass::Exterior);
  for (int z = 1; z < n - 1; ++z)
    for (int y = 1; y < n - 1; ++y)
      for (int x = 1; x < n - 1; ++x) {
        const bool wall = x % 3 == 0;
        const bool hole = (x / 3) % 2 == 0 ? (y == 1 && z == 1) : (y == n - 2 && z == n - 2);
        if (!wall || hole) s.cls[s.spec.index(x, y, z)] = VoxelClass::Interior;
      }
  finish(s, rng, muscles);
  return s;
}

std::vector<uint32_t> random_sources(std::mt19937& rng, const TraversalGraph& g, int count) {
  std::vector<uint32_t> s;
  for (int i = 0; i < count; ++i) s.push_back(uint32_t(rng() % g.size()));
  return s;
}

double random_beta(std::mt19937& rng) {
  static const double betas[] = {0.0, 0.5, 1.0, 2.5};
  return betas[rng() % 4];
}

DistanceProblem problem(const TraversalGraph& graph, int neighbors, const std::vector<Costs>& costs,
                        const std::vector<std::vector<uint32_t>>& sources) {
  DistanceProblem p;
  p.graph = &graph;
  p.neighbors = neighbors;
  p.class_costs = costs;
  p.sources = sources;
  return p;
}

// Solves the problems on the GPU and on the CPU and requires equal fields; returns the stats.
GpuDistanceStats require_equal(VulkanContext& ctx, const Scene& s, int neighbors, const std::vector<Costs>& costs,
                               const std::vector<std::vector<uint32_t>>& sources,
                               const GpuDistanceOptions& options = {},
                               std::vector<std::vector<uint32_t>>* fields = nullptr) {
  GpuDistanceStats stats;
  const DistanceProblem p = problem(s.graph, neighbors, costs, sources);
  const auto gpu = anatomic_distance_gpu(ctx, p, &stats, options);
  if (fields) *fields = gpu;
  REQUIRE(gpu.size() == costs.size());
  for (size_t b = 0; b < costs.size(); ++b) {
    const auto cpu = anatomic_distance_dijkstra(p, b);
    size_t differ = 0;
    for (size_t i = 0; i < cpu.size(); ++i) differ += gpu[b][i] != cpu[i];
    INFO("bone " << b << " of " << costs.size() << ", " << s.graph.size() << " voxels, " << neighbors
                 << " neighbours: " << differ << " voxels differ; " << stats.summary());
    REQUIRE(gpu[b] == cpu);
  }
  return stats;
}

std::vector<Costs> random_costs(std::mt19937& rng, const Scene& s, int bones, int muscles) {
  std::vector<Costs> costs;
  for (int b = 0; b < bones; ++b) {
    std::vector<double> beta(static_cast<size_t>(muscles), 0.0);
    for (auto& x : beta) x = random_beta(rng);
    costs.push_back(class_step_costs(s.classes, beta));
  }
  return costs;
}

}  // namespace

TEST_CASE("gpu distance: equals Dijkstra on random grids with random muscles", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(2024);
  const int kinds = 5;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 8 + int(rng() % 33);   // 8..40
    const int muscles = int(rng() % 4);  // 0..3
    Scene s;
    switch (trial % kinds) {
      case 0: s = random_density(rng, n, 0.9, muscles); break;         // dense
      case 1: s = random_density(rng, n, 0.35, muscles); break;        // sparse, many islands
      case 2: s = random_tubes(rng, n, 6, n * 20, muscles); break;     // narrow tubes
      case 3: s = zigzag_walls(rng, std::max(n, 12), muscles); break;  // maze of walls
      default: s = snake(std::min(n, 24), rng, muscles); break;        // one long path
    }
    if (s.graph.size() == 0) continue;
    const int neighbors = trial % 2 ? 6 : 26;
    const int bones = 1 + int(rng() % 4);
    const auto costs = random_costs(rng, s, bones, muscles);
    std::vector<std::vector<uint32_t>> sources;
    for (int b = 0; b < bones; ++b)  // a few voxels, or a bone-sized blob of them
      sources.push_back(random_sources(rng, s.graph, rng() % 4 == 0 ? 50 : 1 + int(rng() % 3)));
    INFO("trial " << trial << ", grid " << n << ", kind " << trial % kinds);
    require_equal(*ctx, s, neighbors, costs, sources);
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu distance: equals Dijkstra with both neighbourhoods on the same grid", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(5);
  const Scene s = random_density(rng, 32, 0.7, 3);
  const auto costs = random_costs(rng, s, 3, 3);
  const std::vector<std::vector<uint32_t>> sources = {
      random_sources(rng, s.graph, 1), random_sources(rng, s.graph, 40), {}};
  for (int neighbors : {26, 6}) {
    const auto stats = require_equal(*ctx, s, neighbors, costs, sources);
    CHECK(stats.passes > 0);
    CHECK(stats.voxel_updates > 0);
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu distance: a snake far longer than the loop limit per brick still equals Dijkstra", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(11);
  const Scene s = snake(40, rng, 2);
  // One path of ~13,700 voxels: walking it with 26 neighbour reads per voxel is ~356,000 loop
  // iterations, five times lavapipe's cut; the relaxation keeps every invocation far below it.
  REQUIRE(s.graph.size() > 13000);
  const auto costs = random_costs(rng, s, 2, 2);
  // Bone 0 from one end of the snake, bone 1 from its middle.
  const std::vector<std::vector<uint32_t>> sources = {{0}, {uint32_t(s.graph.size() / 2)}};
  for (int neighbors : {26, 6}) {
    const auto stats = require_equal(*ctx, s, neighbors, costs, sources);
    INFO(stats.summary());
    CHECK(stats.passes > 1000);  // the front crosses a brick per pass or so
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu distance: many bones are solved in groups and the sampled read equals the full field", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(3);
  const Scene s = random_density(rng, 16, 0.8, 2);
  const int bones = 70;  // more than one group (64 bones at most per group)
  const auto costs = random_costs(rng, s, bones, 2);
  std::vector<std::vector<uint32_t>> sources;
  for (int b = 0; b < bones; ++b) sources.push_back(random_sources(rng, s.graph, 1 + b % 3));
  std::vector<std::vector<uint32_t>> full;  // the GPU fields, proven equal to Dijkstra's
  const auto stats = require_equal(*ctx, s, 26, costs, sources, {}, &full);
  CHECK(stats.bone_groups == 2);

  std::vector<int32_t> samples;
  for (int v = 0; v < 500; ++v) samples.push_back(v % 7 == 0 ? -1 : int32_t(rng() % s.graph.size()));
  const auto sampled = anatomic_distance_gpu_sampled(*ctx, problem(s.graph, 26, costs, sources), samples);
  REQUIRE(sampled.size() == samples.size() * bones);
  size_t differ = 0;
  for (size_t v = 0; v < samples.size(); ++v)
    for (int b = 0; b < bones; ++b)
      differ += sampled[v * bones + b] != (samples[v] < 0 ? kUnreached : full[b][size_t(samples[v])]);
  CHECK(differ == 0);
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu distance: small bone groups, one round per visit and 2D indirect dispatches change nothing", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(17);
  const Scene s = random_tubes(rng, 28, 5, 500, 2);
  const auto costs = random_costs(rng, s, 5, 2);
  std::vector<std::vector<uint32_t>> sources;
  for (int b = 0; b < 5; ++b) sources.push_back(random_sources(rng, s.graph, 2));
  GpuDistanceOptions options;
  options.bones_per_group = 2;   // three groups
  options.local_iterations = 1;  // bricks that do not settle in one round list themselves again
  options.max_groups_x = 1;      // every indirect dispatch is a column of workgroups
  for (int neighbors : {26, 6}) {
    const auto stats = require_equal(*ctx, s, neighbors, costs, sources, options);
    CHECK(stats.bone_groups == 3);
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu distance: a distance past 32 bits is refused like on the CPU", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  // A straight tube of 12 voxels whose steps cost 2^29 units: the far end lies past 2^32.
  GridSpec g;
  g.dims = {14, 3, 3};
  std::vector<VoxelClass> cls(g.count(), VoxelClass::Exterior);
  for (int x = 1; x <= 12; ++x) cls[g.index(x, 1, 1)] = VoxelClass::Interior;
  MuscleClasses classes;
  const TraversalGraph graph = build_traversal_graph(g, cls, {}, classes);
  const std::vector<Costs> costs = {{{1u << 29, 1u << 29, 1u << 29}}};
  for (int neighbors : {26, 6}) {
    const DistanceProblem p = problem(graph, neighbors, costs, {{0}});
    CHECK_THROWS_AS(anatomic_distance_dijkstra(p), Error);
    try {
      anatomic_distance_gpu(*ctx, p);
      FAIL("the GPU accepted a distance past 32 bits");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::Bind);
    }
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu distance: bad inputs are refused like on the CPU", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(1);
  const Scene s = random_density(rng, 8, 0.9, 1);
  const auto costs = random_costs(rng, s, 1, 1);
  CHECK_THROWS_AS(anatomic_distance_gpu(*ctx, problem(s.graph, 7, costs, {{0}})), Error);
  CHECK_THROWS_AS(anatomic_distance_gpu(*ctx, problem(s.graph, 26, costs, {{uint32_t(s.graph.size())}})), Error);
  CHECK_THROWS_AS(anatomic_distance_gpu(*ctx, problem(s.graph, 26, costs, {{0}, {1}})), Error);
  std::vector<Costs> cheap = costs;
  cheap[0][0][0] = kDistanceUnits - 1;
  CHECK_THROWS_AS(anatomic_distance_gpu(*ctx, problem(s.graph, 26, cheap, {{0}})), Error);
  // Unreached everywhere without sources, and an empty problem list gives an empty answer.
  const auto none = anatomic_distance_gpu(*ctx, problem(s.graph, 26, costs, {{}}));
  CHECK(std::all_of(none[0].begin(), none[0].end(), [](uint32_t d) { return d == kUnreached; }));
  CHECK(anatomic_distance_gpu(*ctx, problem(s.graph, 26, {}, {})).empty());
  test::check_validation_clean(*ctx);
}
