// The order in which the K-nearest solves (nearest_bones_pruned.hpp on the CPU, nearest_bones_gpu.hpp on the
// GPU) take a metric group's bones. Any order gives the same labels; the order decides how much each bone's
// search is pruned, and so the cost.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/anatomic_distance.hpp"

namespace aiw {

// Bones of `group` in the order that keeps every voxel's K-th nearest found so far (what prunes) close to it,
// estimated on a sample of the graph's voxels with straight-line distances to (a sample of) each bone's source
// voxels: each next bone is the one that lowers most the sum over the sampled voxels of their K-th nearest
// chosen distance; on a tie (as for the first K - 1 bones, which complete no voxel's K) the one that lowers
// most the sum of all K nearest (a missing one counts as the grid's diagonal), so the first K are a greedy
// k-median of the body. Then the bone whose sources' centre is nearest the middle of all of them, then the
// group position; bones without sources last. Deterministic.
std::vector<uint32_t> pruning_order(const DistanceProblem& problem, const std::vector<uint32_t>& group, int k);

}  // namespace aiw
