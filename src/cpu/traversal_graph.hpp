// TraversalGraph: the voxels that the anatomic distance (Eq. 1) walks through — every Boundary or
// Interior voxel of the skin (never Exterior) — numbered 0..size()-1 ("compact indices"), with the
// muscle class of each. Its memory follows the body, not the grid's bounding box: voxels are found
// through the 4^3 bricks of core/voxel_bricks.hpp that hold one (a coarse map of 4 bytes per brick
// cell of the grid, and per stored brick its cell and a table of its 64 slots), not through an index
// per grid voxel. About 12 bytes per traversable voxel on a body (slot tables of partly filled surface
// bricks, the slot of each voxel) plus voxel_of_compact and muscle_class.
//
// Compact order: bricks in increasing cell order (x fastest), and within a brick by slot (x, then y,
// then z). Nothing that aiw outputs depends on this order (shortest-path fields are unique; where a
// choice must be made between voxels, such as the nearest voxel to a vertex, it is made by grid index).
//
// Traversable voxels must not touch the grid's border (make_grid leaves a margin), so every neighbour
// of a traversable voxel lies inside the grid.
#pragma once
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/voxel_bricks.hpp"

namespace aiw {

// The 26 (or 6) neighbour offsets in a fixed order, with their step kinds: 0 = face (|offset| = 1),
// 1 = edge (sqrt 2), 2 = corner (sqrt 3). 26: z, then y, then x from -1 to 1 (so the first 13 precede
// the voxel in grid order); 6: -x, +x, -y, +y, -z, +z. Throws Error(Usage) for another count.
struct NeighborOffset {
  glm::ivec3 offset;
  int kind;
};
const std::vector<NeighborOffset>& neighbor_offsets(int neighbors);

struct TraversalGraph {
  GridSpec spec;
  std::vector<int64_t> voxel_of_compact;  // per compact index: its grid voxel's linear index
  std::vector<uint16_t> muscle_class;     // per compact index: index into MuscleClasses::masks (0 = no muscle)

  // Storage (read-only for users; filled by build_traversal_graph). Slot of a voxel: brick * 64 + its
  // bit in the brick (core/voxel_bricks.hpp), the layout of gpu/brick_layout.hpp.
  glm::ivec3 cells{0};                    // brick cells per axis
  std::vector<int32_t> brick_of_cell;     // per cell: brick index, or -1 when none of its voxels is traversable
  std::vector<int32_t> brick_neighbor;    // [brick * 27 + d]: the brick at cell offset (d%3, d/3%3, d/9) - 1, or -1
  std::vector<int32_t> compact_of_slot;   // per slot: compact index, or -1 when the voxel is not traversable
  std::vector<uint32_t> slot_of_compact;  // per compact index: its slot

  size_t size() const { return voxel_of_compact.size(); }

  // Compact index of the voxel at grid coordinates c, or -1 when c is outside the grid or not traversable.
  int32_t compact_at(const glm::ivec3& c) const {
    if (!spec.contains(c)) return -1;
    return compact_in_grid(c);
  }
  // The same for c known to lie inside the grid (e.g. a neighbour of a traversable voxel).
  int32_t compact_in_grid(const glm::ivec3& c) const {
    const int32_t b =
        brick_of_cell[size_t((c.x >> 2) + int64_t(cells.x) * ((c.y >> 2) + int64_t(cells.y) * (c.z >> 2)))];
    return b < 0 ? -1 : compact_of_slot[size_t(b) * kVoxelBrickVoxels + size_t(brick_bit(c))];
  }
  // Compact index of grid voxel `grid_index` (linear), or -1.
  int32_t compact_of(int64_t grid_index) const { return compact_in_grid(spec.coord(grid_index)); }
  // Grid coordinates of compact voxel u.
  glm::ivec3 coord_of(uint32_t u) const { return spec.coord(voxel_of_compact[u]); }

  // Neighbour lookup: out[n] = the compact index of the voxel at neighbor_offsets(neighbors)[n] from
  // compact voxel u, or -1 where that voxel is not traversable. The fast way (three table reads per
  // neighbour, no arithmetic on coordinates) for the solvers' inner loops.
  void neighbors(uint32_t u, int neighbors, int32_t* out) const {
    const uint32_t slot = slot_of_compact[u];
    const int32_t* near = &brick_neighbor[size_t(slot / kVoxelBrickVoxels) * 27];
    const NeighborStep* step = neighbor_steps(neighbors, slot % kVoxelBrickVoxels);
    const int count = neighbors == 6 ? 6 : 26;
    for (int n = 0; n < count; ++n) {
      const int32_t b = near[step[n].dir];
      out[n] = b < 0 ? -1 : compact_of_slot[size_t(b) * kVoxelBrickVoxels + step[n].bit];
    }
  }
  // One neighbour: the compact index of the voxel at `offset` (|offset| <= 1 per axis) from u, or -1.
  int32_t neighbor(uint32_t u, const glm::ivec3& offset) const { return compact_in_grid(coord_of(u) + offset); }

  // Host bytes held.
  uint64_t memory_bytes() const;

  // Where the neighbour at neighbor_offsets(neighbors)[n] of the voxel at `bit` of a brick lies: in the
  // brick at cell direction `dir` (13: the same brick), at bit `bit`. `neighbors` is 6 or 26 (anything
  // else reads as 26; the solvers check it first with neighbor_offsets).
  struct NeighborStep {
    uint8_t dir, bit;
  };
  static const NeighborStep* neighbor_steps(int neighbors, uint32_t bit);
};

// The distinct sets of muscles that occur in the graph. masks[0] is always the empty set.
struct MuscleClasses {
  std::vector<uint64_t> masks;  // bit m set: muscle m contains the voxel
};

// The graph of the non-exterior voxels of `skin`, every muscle class 0. Throws Error(Internal) when a
// traversable voxel touches the grid's border, Error(Bind) past 2^31 - 1 voxels.
TraversalGraph build_traversal_graph(const VoxelBricks& skin);

// Sets every voxel's muscle class from `mask_of_compact` (per compact index, the bit set of muscles
// containing it; at most 64 muscles; empty: no muscles) and fills `classes` with the distinct sets,
// numbered in compact order of first appearance.
void assign_muscle_classes(TraversalGraph& graph, const std::vector<uint64_t>& mask_of_compact, MuscleClasses& classes);

// The same from one VoxelClass per grid voxel and, if not empty, one muscle mask per grid voxel (tests,
// small grids).
TraversalGraph build_traversal_graph(const GridSpec& spec, const std::vector<VoxelClass>& cls,
                                     const std::vector<uint64_t>& muscle_masks, MuscleClasses& classes);

}  // namespace aiw
