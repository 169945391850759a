// BrickLayout: the traversal graph of Eq. 1 (src/cpu/anatomic_distance.hpp) cut into bricks of
// kBrick^3 voxels for the GPU relaxation (src/gpu/anatomic_distance_gpu.hpp). Only bricks that hold a
// traversable voxel are stored, so memory follows the body, not its bounding box.
//
// Slot of a voxel: brick * kBrickVoxels + x + kBrick * (y + kBrick * z), (x, y, z) its position in the
// brick. Bricks are numbered in the linear order of the coarse grid (x fastest), as the shaders
// (shaders/include/anatomic_distance_bricks.glsl) read them.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/anatomic_distance.hpp"

namespace aiw {

// kBrick, kNotTraversable (slot class of a slot that is no part of the graph) and kMixedClasses (brick
// class of a brick whose voxels differ in class): core/shared_constants.h.
constexpr uint32_t kBrickVoxels = kBrick * kBrick * kBrick;

struct BrickLayout {
  glm::ivec3 coarse_dims{0};              // bricks per axis: ceil(grid dims / kBrick)
  uint32_t bricks = 0;                    // bricks holding a traversable voxel
  std::vector<int32_t> neighbor;          // [brick * 27 + dir]: brick at offset dir, or -1 (see the .glsl)
  std::vector<uint32_t> slot_class;       // [slot]: muscle class, or kNotTraversable
  std::vector<uint32_t> brick_class;      // [brick]: the class of all its traversable voxels, or kMixedClasses
  std::vector<uint32_t> slot_of_compact;  // [compact voxel]: its slot
  uint32_t classes = 0;                   // 1 + the largest muscle class used
};

BrickLayout make_brick_layout(const TraversalGraph& graph);

}  // namespace aiw
