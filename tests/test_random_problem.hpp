// Random distance problems for the K-nearest tests (CPU and GPU): a random body on an n^3 grid (a quarter
// of the voxels exterior, three overlapping muscles) and bones with a few random sources each, bone b on the
// (b % metrics)-th of `metrics` random beta columns.
#pragma once
#include <random>
#include <vector>

#include "cpu/anatomic_distance.hpp"
#include "test_meshes.hpp"

namespace aiw::test {

struct RandomCase {
  GridSpec grid;
  MuscleClasses classes;
  TraversalGraph graph;
};

// A random body: a quarter of the voxels exterior, three overlapping muscles.
inline RandomCase random_case(std::mt19937& rng, int n) {
  RandomCase c;
  c.grid = unit_grid(n);
  std::vector<VoxelClass> cls(c.grid.count());
  std::vector<uint64_t> masks(c.grid.count());
  for (int64_t i = 0; i < c.grid.count(); ++i)
    cls[i] = (on_border(c.grid, c.grid.coord(i)) || rng() % 4 == 0) ? VoxelClass::Exterior : VoxelClass::Interior;
  for (auto& m : masks) m = rng() % 3 == 0 ? (rng() % 8) : 0;
  c.graph = build_traversal_graph(c.grid, cls, masks, c.classes);
  return c;
}

// `bones` bones with a few random sources each; `metrics` distinct beta columns, bone b takes column b % metrics.
inline DistanceProblem random_problem(std::mt19937& rng, const RandomCase& c, int neighbors, int bones, int metrics) {
  DistanceProblem p;
  p.graph = &c.graph;
  p.neighbors = neighbors;
  std::vector<std::vector<std::array<uint32_t, 3>>> costs;
  for (int m = 0; m < metrics; ++m)
    costs.push_back(class_step_costs(c.classes, {double(rng() % 3), 0.5 * double(rng() % 4), 1.25 * m}));
  for (int b = 0; b < bones; ++b) {
    p.class_costs.push_back(costs[size_t(b % metrics)]);
    p.sources.emplace_back();
    for (int s = 0; s < 1 + int(rng() % 3); ++s) p.sources.back().push_back(uint32_t(rng() % c.graph.size()));
  }
  return p;
}

}  // namespace aiw::test
