// BrickLayout from a TraversalGraph: the coarse brick map, the 27-neighbour table, slot classes.
#include "gpu/brick_layout.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace aiw {

BrickLayout make_brick_layout(const TraversalGraph& g) {
  BrickLayout L;
  const glm::ivec3 dims = g.spec.dims;
  L.coarse_dims = (dims + (kBrick - 1)) / kBrick;
  const int64_t ncoarse = int64_t(L.coarse_dims.x) * L.coarse_dims.y * L.coarse_dims.z;
  auto coarse_index = [&](const glm::ivec3& c) {
    return c.x + int64_t(L.coarse_dims.x) * (c.y + int64_t(L.coarse_dims.y) * c.z);
  };

  std::vector<int32_t> brick_of(size_t(ncoarse), -1);
  for (int64_t v : g.voxel_of_compact) brick_of[size_t(coarse_index(g.spec.coord(v) / kBrick))] = 0;
  for (int64_t c = 0; c < ncoarse; ++c)
    if (brick_of[size_t(c)] == 0) {
      if (L.bricks >= uint32_t(INT32_MAX) / kBrickVoxels) fail(ErrorKind::Bind, "too many voxel bricks for the GPU");
      brick_of[size_t(c)] = int32_t(++L.bricks);  // 1-based for now: 0 marked "occupied"
    }
  for (auto& b : brick_of) b = b > 0 ? b - 1 : -1;

  L.slot_class.assign(size_t(L.bricks) * kBrickVoxels, kNotTraversable);
  L.slot_of_compact.resize(g.size());
  for (size_t i = 0; i < g.size(); ++i) {
    const glm::ivec3 c = g.spec.coord(g.voxel_of_compact[i]);
    const glm::ivec3 b = c / kBrick, l = c - b * kBrick;
    const uint32_t slot =
        uint32_t(brick_of[size_t(coarse_index(b))]) * kBrickVoxels + uint32_t(l.x + kBrick * (l.y + kBrick * l.z));
    L.slot_of_compact[i] = slot;
    L.slot_class[slot] = g.muscle_class[i];
    L.classes = std::max(L.classes, uint32_t(g.muscle_class[i]) + 1);
  }

  L.brick_class.assign(L.bricks, 0);
  for (uint32_t b = 0; b < L.bricks; ++b) {
    bool first = true;
    for (uint32_t v = 0; v < kBrickVoxels; ++v) {
      const uint32_t c = L.slot_class[size_t(b) * kBrickVoxels + v];
      if (c == kNotTraversable) continue;
      if (first)
        L.brick_class[b] = c, first = false;
      else if (L.brick_class[b] != c)
        L.brick_class[b] = kMixedClasses;
    }
  }

  L.neighbor.assign(size_t(L.bricks) * 27, -1);
  for (int z = 0; z < L.coarse_dims.z; ++z)
    for (int y = 0; y < L.coarse_dims.y; ++y)
      for (int x = 0; x < L.coarse_dims.x; ++x) {
        const int32_t b = brick_of[size_t(coarse_index({x, y, z}))];
        if (b < 0) continue;
        for (int d = 0; d < 27; ++d) {
          const glm::ivec3 n = glm::ivec3(x, y, z) + glm::ivec3(d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1);
          if (glm::any(glm::lessThan(n, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(n, L.coarse_dims))) continue;
          L.neighbor[size_t(b) * 27 + d] = brick_of[size_t(coarse_index(n))];
        }
      }
  return L;
}

}  // namespace aiw
