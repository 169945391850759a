// The K nearest bones of every voxel under Eq. 1 by per-bone Dijkstra with pruning: the fast CPU solver of
// the K-nearest distance stage, equal (==) to the multi-label reference nearest_bones (cpu/nearest_bones.hpp).
//
// Within one metric group (bones with identical step costs), bones are solved one after the other (on T
// threads: T at a time, each taking the next bone when it finishes one). Each voxel keeps the K best labels
// (D, bone) of the bones finished so far, in (distance, bone) order, with the distance of its K-th best as
// one 32-bit word. A bone's Dijkstra does not enter a voxel
// u with tentative distance d when u already holds K finished labels strictly ahead of (d, bone):
//
//  - every finished label is a real path's length, so those K bones are truly ahead of (D_b(u), b) too, and
//    b is not among u's K nearest (if d > D_b(u), the smaller value is offered and judged on its own);
//  - by the argument of nearest_bones.hpp, a bone among the K nearest of v is among the K nearest of every
//    voxel on its shortest path to v; by induction along that path none of them is pruned, so the bone
//    reaches v with its exact distance D_b(v);
//  - a label that is no K-nearest pair of its voxel comes after all K true pairs (its value is at least the
//    bone's true distance), so keeping the K best of everything offered leaves exactly the true K.
//
// So the result depends neither on the bone order nor on which finished labels a worker saw; the order only
// decides how much is pruned.
// Bones are taken in the order of pruning_order.hpp: each next bone the one estimated to bring the sampled
// voxels' K nearest labels closest, so that every voxel soon has K near labels and later bones stop a short
// way past the region they own.
// Bones of different metric groups do not prune each other (the argument does not cross metrics); the
// groups' K best are merged per voxel as in nearest_bones.
#pragma once
#include <functional>

#include "cpu/nearest_bones.hpp"

namespace aiw {

// Called after each bone with the fraction of all bones finished; may throw to stop the solve.
using NearestProgress = std::function<void(double)>;

// The K nearest of every voxel among the bones of `group` (one metric: identical class_costs), equal to
// nearest_bones_in_group(problem, group, k), on `threads` workers. `progress` may be called from any worker.
NearestBones nearest_bones_pruned_in_group(const DistanceProblem& problem, const std::vector<uint32_t>& group, int k,
                                           int threads, const NearestProgress& progress = {});

// The K nearest over all bones of the problem (metric groups one after the other, each on `threads`
// workers), equal to nearest_bones(problem, k, threads). Errors as nearest_bones.
NearestBones nearest_bones_pruned(const DistanceProblem& problem, int k, int threads,
                                  const NearestProgress& progress = {});

// The same labels at `at` only (compact voxels, -1: an empty row): row v of the result is voxel at[v]'s, and
// reached[b] counts the voxels holding bone b among the K nearest of its metric group (with one group: among
// their K nearest). Each metric group's labels of every voxel
// are freed once read, so the solve holds one group's rows and the rows at `at`, not every voxel's twice.
NearestBones nearest_bones_pruned_at(const DistanceProblem& problem, int k, int threads, const std::vector<int32_t>& at,
                                     std::vector<int64_t>& reached, const NearestProgress& progress = {});

}  // namespace aiw
