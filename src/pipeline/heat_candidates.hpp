// The heat weights from the K nearest bones per voxel (--candidates K): the rows completed wherever a bone
// beyond a vertex's K nearest could be among the bones it takes its heat from (docs/method.md, "What the K
// nearest leave out").
//
// The heat weights read a vertex's distances only through its nearest bones: the bones whose selection distance
// (facing, cpu/facing.hpp; with the hand-over, pipeline/chain_handover.hpp, also its blend with the straight line)
// lies within the tie of the row's least, and their distances. A bone b left out of the row is at least
// L_b = max(K-th label, straight line to b's nearest source voxel x kUnitsPerWidthAtLeast) from the sample
// voxel, so its selection distance is at least L_b x 2 / (2 + facing) (the best cosine), and its blend at least
// A x straight_b + (1 - A) x L_b. Where that is above the row's least (times 1 + tie) for both choices, b cannot
// be chosen, and neither can it be the nearest bone that facing's reach and the hand-over's link test read (both
// follow from the row's least). With the facing rule the bound uses the left-out bone's own cosine (its nearest
// source point is found as the facing rule finds it). Elsewhere (a few vertices, at creases, between chains and
// far from every bone) each bone that is open at some vertex is solved by a Dijkstra from its sources up to the
// largest distance at which it could still be chosen anywhere (cpu/anatomic_distance.hpp, `within`), and its
// distance written into the rows of the vertices it leaves out. The selection computed from the completed rows
// then has every bone's field's nearest bones and distances: the heat weights are the same. The cost is at most
// one field per open bone (none on most skins).
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "core/mesh.hpp"
#include "cpu/anatomic_distance.hpp"
#include "cpu/facing.hpp"
#include "pipeline/chain_handover.hpp"

namespace aiw {

struct HeatRowsInput {
  const DistanceProblem* problem = nullptr;          // the bones solved (graph, neighbours, costs, sources)
  const std::vector<uint32_t>* kth = nullptr;        // per vertex (SolveOutput::kth)
  const std::vector<int32_t>* sample = nullptr;      // per vertex: its sample voxel (compact), or -1
  const std::vector<uint32_t>* component = nullptr;  // per compact voxel: its connected part of the grid
  const std::vector<double>* offsets = nullptr;      // per vertex: voxel widths from its sample voxel's centre
  const TriMesh* mesh = nullptr;                     // the welded skin (the grid's units)
  const HeatBones* bones = nullptr;                  // segments, source points and links of the bones solved
  double width = 1;                                  // voxel width, the mesh's units
  double facing = 1, handover = 0, tie = 1e-4;       // as the heat weights choose (cpu/heat_weights.hpp)
  int threads = 1;                                   // workers for the bones' searches
};

struct HeatRows {
  size_t searched = 0;   // vertices where a bone beyond the row could be chosen
  uint64_t settled = 0;  // voxels the open bones' searches settled
};

// The distances the heat weights take (row-major vertices x bones, voxel widths, as
// cpu/weights.hpp's distances_from_fixed_point of `sampled`), with kBeyondRows where a bone left out of the row
// reaches the vertex's voxel (it has a source voxel in the same connected part of the grid): every bone's field
// has a finite distance there, so the heat weights keep that bone's heat flow at the vertex (they drop it only
// where the bone does not reach), while no choice of the nearest bones can take it.
constexpr double kBeyondRows = std::numeric_limits<double>::max();
std::vector<double> heat_distances(const HeatRowsInput& in, const std::vector<uint32_t>& sampled);

// Completes `sampled` (vertices x bones, fixed point, the K nearest of each vertex's sample voxel, kUnreached
// elsewhere) as above. `sources` (over bones->points) keeps the nearest source points it finds.
HeatRows complete_heat_rows(const HeatRowsInput& in, NearestSources& sources, std::vector<uint32_t>& sampled);

}  // namespace aiw
