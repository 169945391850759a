// The pre-flight check of a bind on the Vulkan device: whether the grid of a resolution fits the
// device, decided before anything is allocated on it, and if not, what it needs and the largest
// resolution that fits.
//
// Two stages hold device memory, one after the other (the voxelizer's buffers are freed before the
// distance stage allocates):
//   - the voxelizer, one slab of the grid at a time (gpu/voxelize_gpu.hpp, voxelizer_need);
//   - the distance relaxation, per brick of 4^3 voxels that holds a traversable voxel
//     (gpu/anatomic_distance_gpu.hpp): one bone's field must fit one storage binding.
// The bricks follow the body and are not known before voxelizing. They are estimated by voxelizing
// the skin on the grid's brick cells (a grid 4x coarser, aligned with the bricks, so about 1/64 of the
// work): a cell of a closed skin whose brick holds a traversable voxel is itself Boundary or Interior
// there (a voxel touching the surface lies in a cell touching it; a cell no surface passes through is
// all on one side of it). For open skins the estimate may be off by a few cells; the solver's own
// check (Error(Device) when a field does not fit) still holds.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>

#include "core/grid.hpp"
#include "core/mesh.hpp"
#include "gpu/voxelize_gpu.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

// Bricks of `grid` (4^3 voxels, core/voxel_bricks.hpp) that the skin's traversable voxels occupy,
// estimated as above.
uint64_t estimate_bricks(const GridSpec& grid, const TriMesh& skin);

// Device memory of the distance relaxation for `bricks` bricks and one bone at a time: the largest
// binding (one bone's field) and the total (mirrors the allocations of gpu/anatomic_distance_gpu.cpp).
// With `labels_k` > 0 (--candidates K, gpu/nearest_bones_gpu.hpp) also the K-nearest solve's: the fields of a
// group of K bones, the K labels (two words) of every voxel, counted as every slot of the bricks (the
// traversable voxels are not known before voxelizing; at most that many), each slot's K-th label's distance,
// and the voxels' slots. The label rows are bound one chunk of voxels at a time, so they add no binding.
struct DistanceNeed {
  uint64_t binding = 0, total = 0;
  uint64_t labels = 0;  // of the total: the K-nearest solve's label rows and K-th labels
};
DistanceNeed distance_need(uint64_t bricks, int labels_k = 0);

struct BindDeviceNeed {
  GridSpec grid;
  int labels_k = 0;
  VoxelizerNeed voxelizer;
  uint64_t bricks = 0;  // estimated
  DistanceNeed distance;
  uint64_t binding() const { return voxelizer.binding > distance.binding ? voxelizer.binding : distance.binding; }
  uint64_t total() const { return voxelizer.total > distance.total ? voxelizer.total : distance.total; }
};
BindDeviceNeed bind_device_need(const DeviceInfo& info, const TriMesh& skin, int resolution, int labels_k = 0);

// Fails with Error(Device) when the bind of `skin` at `resolution` (with the K-nearest labels of `labels_k`
// bones per voxel, 0 for every bone's field) cannot fit the device, saying what it needs (the voxelizer's and
// the estimated distance stage's) and the largest resolution that fits (or --device cpu).
void check_bind_fits(const VulkanContext& ctx, const TriMesh& skin, int resolution, int labels_k = 0);

}  // namespace aiw
