// The pre-flight check of a CPU bind that keeps the K nearest bones per voxel (--candidates K): whether their
// labels fit the machine's memory, decided before anything is voxelized.
//
// The CPU K-nearest solve (cpu/nearest_bones_pruned.hpp) keeps K labels of 8 bytes and one K-th distance of 4
// bytes per traversable voxel, besides each worker's distance field (4 bytes per voxel) and settled marks (1),
// the same again for the prune's backward searches, and the rest of the bind (about 31 bytes per voxel).
// The traversable voxels are not known yet; they are at most every voxel of the bricks that hold one, which
// gpu/device_need.hpp estimates from the skin voxelized on the brick cells. Every bone's field (--candidates
// 0) needs only the workers' fields, which is not checked.
#pragma once
#include <cstdint>

#include "core/mesh.hpp"

namespace aiw {

// Host bytes of the K-nearest solve for `bricks` bricks of 4^3 voxels, K labels and `threads` workers.
uint64_t nearest_host_need(uint64_t bricks, int k, int threads);

// Fails with Error(Bind) when labels_k > 0 and the K-nearest solve of `skin` at `resolution` needs more than the
// machine's physical memory, naming what it needs, what the machine has and what to do.
void check_host_fits(const TriMesh& skin, int resolution, int labels_k, int threads);

}  // namespace aiw
