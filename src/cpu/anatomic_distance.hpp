// The anatomic distance of the seed's Eq. 1, computed on the CPU by Dijkstra's algorithm.
//
//   d[n(u)] = d[u] + w + beta[i][m(n(u))] * w                                   (Eq. 1)
//
// docs/method.md ("Stage 2: anatomic distance (Eq. 1)") fixes what the abstract leaves open: a step from a voxel to one
// of its 26 (or 6) neighbours costs |offset| * w * (1 + beta[bone][muscle of the voxel entered]), with |offset| = 1,
// sqrt 2 or sqrt 3. Distances are unsigned 32-bit fixed point, kDistanceUnits per voxel width; each
// of the three step lengths times (1 + beta) is rounded once to units (step_cost), so every path
// length is an exact integer sum and the shortest value is unique: the GPU relaxation has to equal
// this reference exactly (==).
//
// The graph is the set of traversable voxels (Boundary or Interior, never Exterior; cpu/traversal_graph.hpp). Voxels
// inside other bones cost nothing extra. Where muscles overlap, a voxel carries the set of muscles that contain it and
// the step into it costs the largest beta among them for the bone being solved.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/grid.hpp"
#include "cpu/traversal_graph.hpp"

namespace aiw {

// kDistanceUnits (fixed-point units per voxel width) and kUnreached: core/shared_constants.h, which the
// shaders share.

// Step kinds: 0 = face (|offset| = 1), 1 = edge (sqrt 2), 2 = corner (sqrt 3).
// round(kDistanceUnits * |offset| * (1 + beta)); throws aiw::Error(Input) for a negative or non-finite beta
// and for a beta so large that one step would not fit 32 bits.
uint32_t step_cost(int step_kind, double beta);

// Costs of entering a voxel of each muscle class from each step kind, for one bone: the largest beta among
// the class's muscles. beta_of_muscle[m] is beta[bone][m].
std::vector<std::array<uint32_t, 3>> class_step_costs(const MuscleClasses& classes,
                                                      const std::vector<double>& beta_of_muscle);

// The distance problems of a bind's bones on one graph: per bone, a source-to-all shortest path problem.
// Both solvers take it: anatomic_distance_dijkstra (one bone) and the GPU's anatomic_distance_gpu (all).
struct DistanceProblem {
  const TraversalGraph* graph = nullptr;
  int neighbors = 26;                                             // 26 or 6
  std::vector<std::vector<std::array<uint32_t, 3>>> class_costs;  // per bone, per muscle class (class_step_costs)
  std::vector<std::vector<uint32_t>> sources;                     // per bone, compact indices at distance 0
  // 0: every bone's whole field. K >= 1: per voxel only its K nearest bones (cpu/nearest_bones.hpp); the
  // others read as unreached. K >= bones() is the same as 0.
  int candidates = 0;
  // Grids of at least this many voxels visit each bucket of the queue in memory order (faster on large
  // grids, the same result: see anatomic_distance.cpp). Tests lower it to cover that path.
  int64_t sort_buckets_from_voxels = int64_t(1) << 24;

  size_t bones() const { return sources.size(); }
  bool nearest_only() const { return candidates > 0 && size_t(candidates) < bones(); }
};

// Dijkstra (bucket queue, exact) over the traversal graph for bone `bone` of the problem: per compact voxel,
// the cheapest path length from any of its sources in fixed-point units, or kUnreached. Throws
// aiw::Error(Bind) if a distance would overflow 32 bits, Error(Internal) for inconsistent inputs.
// With `within` (fixed-point units), the search stops once every voxel at most that far is settled; the voxels
// farther away read kUnreached (the heat weights' completed rows, pipeline/heat_candidates.hpp).
constexpr uint64_t kEveryVoxel = ~uint64_t(0);
std::vector<uint32_t> anatomic_distance_dijkstra(const DistanceProblem& problem, size_t bone = 0,
                                                 uint64_t within = kEveryVoxel);

}  // namespace aiw
