#include "core/voxel_bricks.hpp"

#include <string>

#include "core/error.hpp"

namespace aiw {

VoxelBricks::VoxelBricks(const GridSpec& grid) : spec(grid) {
  cells = (grid.dims + (kVoxelBrick - 1)) / kVoxelBrick;
  brick_of_cell.assign(size_t(int64_t(cells.x) * cells.y * cells.z), -1);
}

VoxelClass VoxelBricks::at(const glm::ivec3& c) const {
  if (!spec.contains(c)) return VoxelClass::Exterior;
  const int32_t b = brick_of_cell[size_t(cell_of(c))];
  if (b < 0) return VoxelClass::Exterior;
  const int bit = brick_bit(c);
  if ((boundary[size_t(b)] >> bit) & 1) return VoxelClass::Boundary;
  return ((interior[size_t(b)] >> bit) & 1) ? VoxelClass::Interior : VoxelClass::Exterior;
}

std::array<uint64_t, 3> VoxelBricks::counts() const {
  std::array<uint64_t, 3> n = {0, 0, 0};
  for (size_t b = 0; b < bricks(); ++b) {
    n[2] += uint64_t(popcount64(boundary[b]));
    n[1] += uint64_t(popcount64(interior[b]));
  }
  n[0] = uint64_t(spec.count()) - n[1] - n[2];
  return n;
}

void VoxelBricks::append(int64_t cell, uint64_t boundary_bits, uint64_t interior_bits) {
  if ((boundary_bits | interior_bits) == 0) return;
  if (cell < 0 || size_t(cell) >= brick_of_cell.size() || (!cell_of_brick.empty() && cell <= cell_of_brick.back()))
    fail(ErrorKind::Internal, "VoxelBricks: bricks must be appended once each, in increasing cell order");
  if (bricks() >= size_t(INT32_MAX)) fail(ErrorKind::Bind, "too many voxel bricks");
  brick_of_cell[size_t(cell)] = int32_t(bricks());
  cell_of_brick.push_back(cell);
  boundary.push_back(boundary_bits);
  interior.push_back(interior_bits & ~boundary_bits);
}

uint64_t VoxelBricks::memory_bytes() const {
  return brick_of_cell.capacity() * sizeof(int32_t) + cell_of_brick.capacity() * sizeof(int64_t) +
         (boundary.capacity() + interior.capacity()) * sizeof(uint64_t);
}

std::vector<VoxelClass> VoxelBricks::dense() const {
  std::vector<VoxelClass> out(size_t(spec.count()), VoxelClass::Exterior);
  for (size_t b = 0; b < bricks(); ++b) {
    const int64_t cell = cell_of_brick[b];
    const glm::ivec3 c0 =
        glm::ivec3(int(cell % cells.x), int((cell / cells.x) % cells.y), int(cell / (int64_t(cells.x) * cells.y))) *
        kVoxelBrick;
    for (int bit = 0; bit < kVoxelBrickVoxels; ++bit) {
      const glm::ivec3 c = c0 + glm::ivec3(bit & 3, (bit >> 2) & 3, bit >> 4);
      if ((boundary[b] >> bit) & 1)
        out[size_t(spec.index(c.x, c.y, c.z))] = VoxelClass::Boundary;
      else if ((interior[b] >> bit) & 1)
        out[size_t(spec.index(c.x, c.y, c.z))] = VoxelClass::Interior;
    }
  }
  return out;
}

VoxelBricks VoxelBricks::from_dense(const GridSpec& grid, const std::vector<VoxelClass>& classes) {
  if (int64_t(classes.size()) != grid.count()) fail(ErrorKind::Internal, "voxel class grid has the wrong size");
  VoxelBricks out(grid);
  for (int cz = 0; cz < out.cells.z; ++cz)
    for (int cy = 0; cy < out.cells.y; ++cy)
      for (int cx = 0; cx < out.cells.x; ++cx) {
        uint64_t bnd = 0, inr = 0;
        for (int bit = 0; bit < kVoxelBrickVoxels; ++bit) {
          const glm::ivec3 c = glm::ivec3(cx, cy, cz) * kVoxelBrick + glm::ivec3(bit & 3, (bit >> 2) & 3, bit >> 4);
          if (!grid.contains(c)) continue;
          const VoxelClass k = classes[size_t(grid.index(c.x, c.y, c.z))];
          if (k == VoxelClass::Boundary) bnd |= uint64_t(1) << bit;
          if (k == VoxelClass::Interior) inr |= uint64_t(1) << bit;
        }
        out.append(cx + int64_t(out.cells.x) * (cy + int64_t(out.cells.y) * cz), bnd, inr);
      }
  return out;
}

}  // namespace aiw
