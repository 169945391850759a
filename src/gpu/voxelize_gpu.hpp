// Voxelization on the GPU: the twins of voxelize_skin_bricks, voxelize_skin and voxelize_occupancy
// (src/cpu/voxelize.hpp), with the same contract and the same grid, bit for bit (==).
//
// Method: the host snaps the mesh with the CPU's snap_triangles (which splits every triangle to at
// most kMaxTriangleExtent lattice units along each axis) and prepares, per triangle, the exact integer
// data of the CPU's tests: the separating axes of mark_boundary with their intervals divided by the
// voxel width, and per axis the counter-clockwise projection of interior_votes. The device does no
// floating point and no 64-bit arithmetic. The grid is worked off in slabs of whole brick layers along
// z (as voxelize_skin_bricks does), so the device holds one slab's voxels at a time, and the result
// comes back as VoxelBricks. Work is one invocation per (triangle, column) from a host-built list
// (binary search over per-triangle prefix counts), so no invocation loops more than a few dozen times
// however large a mesh is (lavapipe cuts loops at 65,535 iterations). Per slab:
//   1. boundary (shaders/voxelize_boundary.comp): per column along the dominant axis of the
//      triangle's plane, the <= 4 voxels whose box meets the plane, each decided by the SAT test;
//      atomicOr into the slab's bit grid.
//   2. interior, per axis: crossings (voxelize_crossings.comp, atomicAdd into the slab's int32 delta
//      grid and the column totals), then one invocation per column sums the deltas along it and adds a
//      vote where W != 0 and W != total (voxelize_sweep.comp; 2-bit votes per voxel). Columns along z
//      cross every slab: their totals are summed once for the whole grid first, and their winding is
//      carried from one slab to the next (the CPU's ZColumns).
//   3. classification (voxelize_classify.comp): one invocation per 4^3 brick cell packs its boundary
//      and interior masks; the host keeps the cells that hold a non-exterior voxel.
// Integer atomics commute, so the grid does not depend on the order of the triangles or the threads.
//
// Why 32 bits are exact. Let E = kMaxTriangleExtent = 2^12 bound every triangle's lattice extent
// along every axis (snap_triangles), lo/hi its lattice bounding box, and o = floor((lo + hi) / 128)
// per axis its origin voxel. Then:
//   - every voxel a triangle can touch lies in [ceil(lo/64) - 1, floor(hi/64)], so l = idx - o has
//     |l_i| <= E/128 + 1 = 33; every vertex has |v_i - 64 o_i| <= E/2 + 64 = 2112;
//   - the normal n = (v1 - v0) x (v2 - v0): |n_i| is twice the area of the triangle's projection,
//     which lies in an E x E square, so |n_i| <= E^2 = 2^24 and |n|_1 <= 3 * 2^24; the edge axes
//     e x unit and the plane of a zero-area triangle have |a|_1 <= 2E;
//   - so the device's products a . l have |a . l| <= 33 * 3 * 2^24 < 1.67e9 < 2^31, and so does the
//     plane's m[c] (ic - o[c]) + r for every candidate ic; the host computes each axis's interval
//     from the vertices relative to 64 o in int64 and stores it divided by 64: |lo|, |hi| <=
//     (2112 * 3 * 2^24 + 64 * 3 * 2^24) / 64 + 1 < 1.72e9 < 2^31;
//   - the crossings: vertices are lattice points (|p| <= 2^19) and column centres lie inside the
//     triangle's projected box, so each edge function cross2 is a difference of two products of
//     factors <= E: |l_i| <= 2^25; twice the area A <= E^2 = 2^24. Inside the triangle l_i >= 0 and
//     l0 + l1 + l2 = A. Heights are stored relative to 64 k0, k0 = floor(min h / 64), so 0 <= h' <=
//     E + 63; with h' = 64 q + r (q <= 64, r < 64), S1 = sum l q <= 64 A <= 2^30 and S2 = sum l r
//     < 64 A. With S1 = Q A + R, the CPU's k = floor((num - 32 A) / (64 A)) + 1 is k0 + Q + f + 1,
//     f = floor((64 R + S2 - 32 A) / (64 A)) in {-1, 0, 1}, where 64 R + S2 <= 127 A - 64 < 2^31.
//
// Device memory: one slab's voxels (5 bits of boundary, votes and masks, 32 bits of crossing deltas
// each) plus two int32 per (x, y) column for the z axis and the triangle records; a slab holds at most
// min(maxStorageBufferRange / 4, kSlabVoxels) voxels and at least one brick layer. Errors: what
// snap_triangles throws (Error(Input)); Error(Device) when one brick layer exceeds the device's limits,
// the records exceed one binding, or Vulkan fails.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "core/mesh.hpp"
#include "core/voxel_bricks.hpp"
#include "cpu/voxelize.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

struct GpuVoxelizeStats {
  uint32_t triangles = 0;         // snapped triangles (after splitting)
  uint64_t boundary_columns = 0;  // (triangle, column) invocations of the boundary kernel, all slabs
  uint64_t crossing_columns = 0;  // (triangle, column) invocations of the crossing kernel, all axes and slabs
  uint32_t slabs = 0;             // slabs of brick layers along z
  uint32_t slab_depth = 0;        // voxels along z per slab (the last may be thinner)
  uint32_t dispatches = 0;
  uint64_t device_bytes = 0;    // device memory of the call's buffers (held at once)
  double device_ms = 0;         // GPU time of the submissions (timestamps; 0 without them)
  double wall_ms = 0;           // the whole call: snapping, preparation, uploads, kernels, read-back
  std::string summary() const;  // one line
};

// Same result as voxelize_skin_bricks, bit for bit, computed on the Vulkan device. `progress`, when
// given, is called with the fraction of slabs done.
VoxelBricks voxelize_skin_bricks_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& skin,
                                     GpuVoxelizeStats* stats = nullptr,
                                     const std::function<void(double)>& progress = {});
// Same result as voxelize_skin (one class per grid voxel; small grids and tests).
std::vector<VoxelClass> voxelize_skin_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& skin,
                                          GpuVoxelizeStats* stats = nullptr);

// Same result as voxelize_occupancy_window (the same window, the same values), computed on the Vulkan
// device over the window only.
WindowOccupancy voxelize_occupancy_window_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                              GpuVoxelizeStats* stats = nullptr);
// Same result as voxelize_occupancy, bit for bit (the window's occupancy as a whole-grid array).
std::vector<uint8_t> voxelize_occupancy_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                            GpuVoxelizeStats* stats = nullptr);

// Device memory the voxelizer needs for a grid, by its sizing: the largest single binding, the total,
// and the slab depth it would use. `slab_voxels` 0: the default (min(max_binding / 4, kSlabVoxels)).
struct VoxelizerNeed {
  uint64_t binding = 0, total = 0;
  uint32_t slab_depth = 0;
};
VoxelizerNeed voxelizer_need(const GridSpec& grid, uint64_t max_binding, uint64_t slab_voxels = 0);

// (The pre-flight check of a bind, with the distance stage's need too: gpu/device_need.hpp.)

namespace detail {
// Knobs for tests, so that small grids exercise several slabs and work-list batches; 0 keeps the
// default (slabs as large as one storage binding allows, batches of 2^30 invocations).
struct GpuVoxelizeTuning {
  uint64_t slab_voxels = 0;  // most voxels of one slab (at least one brick layer is taken)
  uint64_t batch_items = 0;  // most invocations per dispatch (an entry larger than this gets its own)
};
VoxelBricks voxelize_bricks_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                const GpuVoxelizeTuning& tuning, GpuVoxelizeStats* stats = nullptr,
                                const std::function<void(double)>& progress = {});
WindowOccupancy voxelize_occupancy_window_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                              const GpuVoxelizeTuning& tuning, GpuVoxelizeStats* stats = nullptr);
}  // namespace detail

}  // namespace aiw
