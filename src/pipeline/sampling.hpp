// Where each skin vertex reads its distances (docs/method.md, "Stage 3: weights (Eq. 2)"): the voxel that holds it, or,
// when that voxel is not traversable or lies in a part of the skin that no bone's sources reach (a separate island),
// the nearest traversable voxel that some bone reaches (Euclidean distance between centres and the vertex).
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/anatomic_distance.hpp"

namespace aiw {

// Connected components of the traversal graph under the given neighbourhood (6 or 26): a label per compact
// voxel, labels 0..count-1.
std::vector<uint32_t> connected_components(const TraversalGraph& graph, int neighbors, uint32_t& count);

// The compact voxel each vertex samples, given which components hold a source. Returns -1 for a vertex when
// no component holds a source.
std::vector<int32_t> sample_voxels(const TraversalGraph& graph, const std::vector<glm::vec3>& vertices,
                                   const std::vector<uint32_t>& component, const std::vector<bool>& component_sourced,
                                   size_t& moved);

}  // namespace aiw
