#include "cpu/traversal_graph.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <string>

#include "core/error.hpp"

namespace aiw {

const std::vector<NeighborOffset>& neighbor_offsets(int neighbors) {
  static const std::vector<NeighborOffset> six = {{{-1, 0, 0}, 0}, {{1, 0, 0}, 0},  {{0, -1, 0}, 0},
                                                  {{0, 1, 0}, 0},  {{0, 0, -1}, 0}, {{0, 0, 1}, 0}};
  static const std::vector<NeighborOffset> twenty_six = [] {
    std::vector<NeighborOffset> v;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const int n = std::abs(x) + std::abs(y) + std::abs(z);
          if (n > 0) v.push_back({{x, y, z}, n - 1});
        }
    return v;
  }();
  if (neighbors == 6) return six;
  if (neighbors == 26) return twenty_six;
  fail(ErrorKind::Usage, "neighbours must be 6 or 26, not " + std::to_string(neighbors));
}

const TraversalGraph::NeighborStep* TraversalGraph::neighbor_steps(int neighbors, uint32_t bit) {
  // [0]: the 6-neighbourhood, [1]: the 26-neighbourhood; per bit, per neighbour
  static const std::vector<NeighborStep> table = [] {
    std::vector<NeighborStep> t(2 * kVoxelBrickVoxels * 26);
    for (int k = 0; k < 2; ++k) {
      const auto& offs = neighbor_offsets(k == 0 ? 6 : 26);
      for (int b = 0; b < kVoxelBrickVoxels; ++b)
        for (size_t n = 0; n < offs.size(); ++n) {
          const glm::ivec3 q = glm::ivec3(b & 3, (b >> 2) & 3, b >> 4) + offs[n].offset;  // -1..4 per axis
          const int dir = ((q.x >> 2) + 1) + 3 * ((q.y >> 2) + 1) + 9 * ((q.z >> 2) + 1);
          t[size_t((k * kVoxelBrickVoxels + b) * 26) + n] = {uint8_t(dir), uint8_t(brick_bit(q))};
        }
    }
    return t;
  }();
  return &table[size_t(((neighbors == 26 ? 1 : 0) * kVoxelBrickVoxels + int(bit)) * 26)];
}

uint64_t TraversalGraph::memory_bytes() const {
  return voxel_of_compact.capacity() * sizeof(int64_t) + muscle_class.capacity() * sizeof(uint16_t) +
         brick_of_cell.capacity() * sizeof(int32_t) + brick_neighbor.capacity() * sizeof(int32_t) +
         compact_of_slot.capacity() * sizeof(int32_t) + slot_of_compact.capacity() * sizeof(uint32_t);
}

TraversalGraph build_traversal_graph(const VoxelBricks& skin) {
  TraversalGraph g;
  g.spec = skin.spec;
  g.cells = skin.cells;
  g.brick_of_cell = skin.brick_of_cell;  // the same bricks: those holding a non-exterior voxel
  const size_t nb = skin.bricks();
  uint64_t total = 0;
  for (size_t b = 0; b < nb; ++b) total += uint64_t(popcount64(skin.boundary[b] | skin.interior[b]));
  if (total >= uint64_t(INT32_MAX)) fail(ErrorKind::Bind, "too many traversable voxels");
  g.compact_of_slot.assign(nb * kVoxelBrickVoxels, -1);
  g.brick_neighbor.reserve(nb * 27);
  g.voxel_of_compact.reserve(size_t(total));
  g.slot_of_compact.reserve(size_t(total));
  const glm::ivec3 last = g.spec.dims - 1;
  for (size_t b = 0; b < nb; ++b) {
    const int64_t cell = skin.cell_of_brick[b];
    const glm::ivec3 c0 = glm::ivec3(int(cell % g.cells.x), int((cell / g.cells.x) % g.cells.y),
                                     int(cell / (int64_t(g.cells.x) * g.cells.y))) *
                          kVoxelBrick;
    for (int d = 0; d < 27; ++d) {
      const glm::ivec3 n = c0 / kVoxelBrick + glm::ivec3(d % 3, d / 3 % 3, d / 9) - 1;
      const bool inside = glm::all(glm::greaterThanEqual(n, glm::ivec3(0))) && glm::all(glm::lessThan(n, g.cells));
      g.brick_neighbor.push_back(inside ? skin.brick_of_cell[size_t(skin.cell_of(n * kVoxelBrick))] : -1);
    }
    for (uint64_t m = skin.boundary[b] | skin.interior[b]; m != 0; m &= m - 1) {
      const int bit = std::countr_zero(m);  // the lowest set bit
      const glm::ivec3 at = c0 + glm::ivec3(bit & 3, (bit >> 2) & 3, bit >> 4);
      if (glm::any(glm::equal(at, glm::ivec3(0))) || glm::any(glm::equal(at, last)))
        fail(ErrorKind::Internal, "a traversable voxel touches the grid border; the grid needs a margin");
      const uint32_t slot = uint32_t(b * kVoxelBrickVoxels + size_t(bit));
      g.compact_of_slot[slot] = int32_t(g.voxel_of_compact.size());
      g.slot_of_compact.push_back(slot);
      g.voxel_of_compact.push_back(g.spec.index(at.x, at.y, at.z));
    }
  }
  g.muscle_class.assign(g.voxel_of_compact.size(), 0);
  return g;
}

void assign_muscle_classes(TraversalGraph& g, const std::vector<uint64_t>& mask_of_compact, MuscleClasses& classes) {
  classes.masks.assign(1, 0);
  if (mask_of_compact.empty()) {
    g.muscle_class.assign(g.size(), 0);
    return;
  }
  if (mask_of_compact.size() != g.size()) fail(ErrorKind::Internal, "muscle masks do not match the voxel graph");
  std::vector<std::pair<uint64_t, uint16_t>> seen;  // small: the distinct masks found so far
  for (size_t i = 0; i < g.size(); ++i) {
    const uint64_t m = mask_of_compact[i];
    uint16_t c = 0;
    if (m != 0) {
      bool found = false;
      for (const auto& [mask, idx] : seen)
        if (mask == m) {
          c = idx;
          found = true;
          break;
        }
      if (!found) {
        if (classes.masks.size() >= 65535) fail(ErrorKind::Bind, "too many distinct muscle overlaps");
        c = uint16_t(classes.masks.size());
        classes.masks.push_back(m);
        seen.push_back({m, c});
      }
    }
    g.muscle_class[i] = c;
  }
}

TraversalGraph build_traversal_graph(const GridSpec& spec, const std::vector<VoxelClass>& cls,
                                     const std::vector<uint64_t>& muscle_masks, MuscleClasses& classes) {
  if (!muscle_masks.empty() && int64_t(muscle_masks.size()) != spec.count())
    fail(ErrorKind::Internal, "muscle mask grid has the wrong size");
  TraversalGraph g = build_traversal_graph(VoxelBricks::from_dense(spec, cls));
  std::vector<uint64_t> per_compact;
  if (!muscle_masks.empty()) {
    per_compact.resize(g.size());
    for (size_t i = 0; i < g.size(); ++i) per_compact[i] = muscle_masks[size_t(g.voxel_of_compact[i])];
  }
  assign_muscle_classes(g, per_compact, classes);
  return g;
}

}  // namespace aiw
