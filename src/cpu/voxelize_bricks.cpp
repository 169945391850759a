// voxelize_skin_bricks (voxelize.hpp): the skin's classes slab by slab, kept as bricks. Each slab is
// whole brick layers along z; its boundary comes from mark_boundary on the slab as a grid of its own
// (the triangles shifted along z by whole voxels, exact), its votes from slab_votes, and its bricks
// are appended in cell order.
#include <algorithm>

#include "core/error.hpp"
#include "cpu/voxelize.hpp"

namespace aiw {

namespace {

// Appends the bricks of the slab's cell layers to `out`; flags and votes are the slab's, dense.
void append_slab(VoxelBricks& out, int z0, int z1, const std::vector<uint8_t>& flags,
                 const std::vector<uint8_t>& votes) {
  const GridSpec& g = out.spec;
  const int64_t nx = g.dims.x, ny = g.dims.y;
  for (int cz = z0 / kVoxelBrick; cz * kVoxelBrick < z1; ++cz)
    for (int cy = 0; cy < out.cells.y; ++cy)
      for (int cx = 0; cx < out.cells.x; ++cx) {
        uint64_t bnd = 0, inr = 0;
        for (int bit = 0; bit < kVoxelBrickVoxels; ++bit) {
          const glm::ivec3 c = glm::ivec3(cx, cy, cz) * kVoxelBrick + glm::ivec3(bit & 3, (bit >> 2) & 3, bit >> 4);
          if (c.x >= nx || c.y >= ny || c.z >= z1) continue;
          const size_t i = size_t(c.x + nx * (c.y + ny * (c.z - z0)));
          if (flags[i])
            bnd |= uint64_t(1) << bit;
          else if (interior_by_votes(votes[i]))
            inr |= uint64_t(1) << bit;
        }
        out.append(out.cell_of(glm::ivec3(cx, cy, cz) * kVoxelBrick), bnd, inr);
      }
}

}  // namespace

int slab_depth(const glm::ivec3& dims, uint64_t slab_voxels) {
  const uint64_t layer = uint64_t(dims.x) * uint64_t(dims.y) * kVoxelBrick;
  const uint64_t layers = std::max<uint64_t>(1, slab_voxels / layer);
  const uint64_t all = uint64_t(dims.z + kVoxelBrick - 1) / kVoxelBrick;
  return int(std::min(layers, all) * kVoxelBrick);
}

VoxelBricks voxelize_skin_bricks(const GridSpec& grid, const TriMesh& skin, const std::function<void(double)>& progress,
                                 uint64_t slab_voxels) {
  const std::vector<LatticeTriangle> triangles = snap_triangles(grid, skin);
  check_lattice_bounds(grid, triangles);
  VoxelBricks out(grid);
  ZColumns columns = z_columns(grid, triangles);
  const int depth = slab_depth(grid.dims, slab_voxels);
  std::vector<LatticeTriangle> near;
  for (int z0 = 0; z0 < grid.dims.z; z0 += depth) {
    const int z1 = std::min(grid.dims.z, z0 + depth);
    // the triangles that reach the slab or a voxel next to it (and, for the first, all below it)
    near.clear();
    for (const LatticeTriangle& t : triangles) {
      const int64_t lo = std::min({t.v[0].z, t.v[1].z, t.v[2].z}), hi = std::max({t.v[0].z, t.v[1].z, t.v[2].z});
      if (lo <= kLatticeUnits * (z1 + 1) && (hi >= kLatticeUnits * (z0 - 1) || z0 == 0)) near.push_back(t);
    }
    const Slab slab = slab_of(grid, near, z0, z1);
    std::vector<uint8_t> flags;
    mark_boundary(slab.grid, slab.triangles, flags);
    const std::vector<uint8_t> votes = slab_votes(grid, near, z0, z1, columns);
    append_slab(out, z0, z1, flags, votes);
    if (progress) progress(double(z1) / double(grid.dims.z));
  }
  if (progress) progress(1.0);
  return out;
}

}  // namespace aiw
