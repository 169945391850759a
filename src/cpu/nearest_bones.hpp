// The K nearest bones of every voxel under Eq. 1, computed on the CPU by a multi-label Dijkstra: the CPU
// reference (the specification) of the K-nearest distance stage (issue #12 item 2).
//
// For bone b and voxel v let D_b(v) be the anatomic distance of Eq. 1 (anatomic_distance_dijkstra's
// value). The K nearest bones of v are the K smallest pairs (D_b(v), b) in lexicographic order among the
// bones that reach v: distance first, ties broken by the lower bone index, so the set is unique. This
// solver returns, per voxel, exactly those K pairs with their exact distances, without computing any
// whole field D_b.
//
// Why it is exact (docs/method.md, "Stage 2", K nearest bones). Within one group of bones that share a
// metric (identical step costs per muscle class, i.e. identical beta columns: every GVB bind is one
// group), the cost of a path depends only on the voxels it enters, not on the bone. If bone b is among
// the K nearest of v and u lies on a shortest path of b to v, then b is among the K nearest of u: each
// bone c with (D_c(u), c) < (D_b(u), b) has D_c(v) <= D_c(u) + len(u..v) <= D_b(u) + len(u..v) = D_b(v)
// (strictly where D_c(u) < D_b(u), else c < b), so K bones ahead of b at u would be K bones ahead of it at
// v. A Dijkstra over labels (distance, bone, voxel), settled in increasing (distance, bone) order, in
// which every voxel holds at most K labels (settled or tentative, at most one per bone; a better label
// replaces the bone's own, an empty slot or the worst tentative one, and is refused when K labels ahead
// of it are held), therefore settles every true K-nearest pair along a path of true K-nearest pairs, with
// its exact distance: each label is a real path's length, so K labels ahead of a true pair would mean K
// bones truly ahead of it; a label that is no K-nearest pair comes after all of the voxel's K true pairs
// and is refused or pushed out. Bones
// of different groups (AIW: their own beta columns) are solved group by group, and each voxel keeps the K
// best pairs over all groups (each group's K contains that group's members of the overall K).
//
// Cost: about K labels per voxel and group instead of one distance per voxel and bone, so time and memory
// are flat in the number of bones beyond K.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/anatomic_distance.hpp"

namespace aiw {

constexpr uint16_t kNoBone = 0xFFFF;

// Per compact voxel, its K nearest (bone, distance) pairs, sorted by (distance, bone); a voxel reached by
// fewer than K bones has its last slots at kUnreached / kNoBone.
struct NearestBones {
  int k = 0;
  std::vector<uint32_t> distance;  // [voxel * k + slot], fixed-point units (kDistanceUnits per voxel width)
  std::vector<uint16_t> bone;      // [voxel * k + slot], bone index of the problem, or kNoBone
};

// The groups of bones that share a metric: bones with identical class_costs, each group in increasing bone
// order, groups ordered by their first bone.
std::vector<std::vector<uint32_t>> bones_by_metric(const DistanceProblem& problem);

// The K nearest bones of every voxel among the bones of `group` (one metric: identical class_costs),
// by the multi-label Dijkstra above. 1 <= k; bones index the problem's bones (< 65535). Throws
// aiw::Error(Bind) if a distance would overflow 32 bits, Error(Internal) for inconsistent inputs.
NearestBones nearest_bones_in_group(const DistanceProblem& problem, const std::vector<uint32_t>& group, int k);

// Throws Error(Internal) unless `group` is a non-empty list of the problem's bones sharing one metric, k >= 1
// and every step costs at least one voxel width.
void check_metric_group(const DistanceProblem& problem, const std::vector<uint32_t>& group, int k);

// Per voxel, the K smallest (distance, bone) pairs of the parts' lists (each sorted that way, K slots each).
NearestBones merge_nearest_groups(const std::vector<NearestBones>& parts, size_t voxels, int k);

// The K nearest over all bones of the problem: every metric group solved by nearest_bones_in_group
// (groups in parallel on `threads` workers), merged per voxel by (distance, bone).
NearestBones nearest_bones(const DistanceProblem& problem, int k, int threads);

}  // namespace aiw
