// The bones a --candidates K solve leaves out of a vertex's row, in Eq. 2's prune (docs/method.md, Stage 2,
// "What the K nearest leave out").
//
// Eq. 2 normalises each vertex's weights over every bone, and --prune drops the influences whose share of
// that total is under the threshold. The K-nearest solve gives each vertex only its sample voxel's K nearest
// bones, exactly; a bone beyond them is not unreachable but at least as far as the K-th label, and its weight
// still counts in the total. Counting it as unreached raises every share and keeps influences that every
// bone's field prunes: where many bones lie at similar distances (the thorax of a six-legged insect, where a
// dozen leg and wing bones start) the scores moved by 10 %.
//
// left_out_weight gives, per vertex, a value T for that missing part of the total such that the prune keeps
// exactly the influences it keeps with every bone's field:
//   - an upper bound first, from two lower bounds of each left-out bone's distance D_b: the K-th label's
//     distance at the sample voxel (the K nearest are the K smallest (D, bone)), and the straight line from
//     the voxel's centre to the bone's nearest source voxel times 4095.5 units per voxel width (every step
//     costs at least round(4096 |step| (1 + beta)) >= 4095.5 |step|, and the steps are at least as long as
//     the line between the path's ends);
//   - the prune's kept count only falls as the total grows, so where it is the same with T = 0 and with the
//     bound, it is the same with the true weight: done;
//   - elsewhere (a few % of the vertices), the true distances of the left-out bones are found by a Dijkstra
//     backwards from the sample voxel (path costs are those of the voxels entered, so the reverse step from
//     x to its neighbour y costs entering x; one search per metric group), level by level, until the kept
//     count is the same at both ends of [bones found, bones found + bound of the rest].
// Each bone counts with its distance plus the vertex's offset from the voxel's centre, as the row's bones do.
// A voxel holding fewer than K labels is reached by no other bone (T = 0). Only the prune reads T; the kept
// weights stay normalised over the kept bones, so the result is every bone's field's.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/anatomic_distance.hpp"
#include "cpu/weights.hpp"

namespace aiw {

struct LeftOutInput {
  const DistanceProblem* problem = nullptr;        // the bones solved (graph, neighbours, costs, sources)
  const std::vector<uint32_t>* sampled = nullptr;  // vertices x bones (SolveOutput::sampled, foreign bones masked)
  const std::vector<uint32_t>* kth = nullptr;      // per vertex (SolveOutput::kth)
  const std::vector<int32_t>* sample = nullptr;    // per vertex: its sample voxel (compact), or -1
  const std::vector<double>* offsets = nullptr;    // per vertex: voxel widths from its sample voxel's centre
  // [vertex joint set][bone]: whether the bone may weight vertices of that set; empty: every bone everywhere
  std::vector<std::vector<char>> allowed;
  const std::vector<int>* joint_set = nullptr;  // per vertex, when `allowed` is not empty
  WeightOptions weights;
  int threads = 1;  // workers for the backward searches
};

struct LeftOut {
  std::vector<double> tail;  // per vertex: T above (empty when kth is)
  double bound_sum = 0;      // sum of the upper bounds (tests: >= the true weights' sum)
  size_t searched = 0;       // vertices whose left-out bones were searched
  uint64_t settled = 0;      // voxels those searches settled
};

LeftOut left_out_weight(const LeftOutInput& in);

// The upper bound alone, per vertex (the first step above).
std::vector<double> left_out_bound(const LeftOutInput& in);

}  // namespace aiw
