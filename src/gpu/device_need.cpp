// The pre-flight check (device_need.hpp): the voxelizer's sizing and the distance stage's, estimated from
// the skin voxelized on the brick cells.
#include "gpu/device_need.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"
#include "core/voxel_bricks.hpp"
#include "cpu/voxelize.hpp"

namespace aiw {

uint64_t estimate_bricks(const GridSpec& grid, const TriMesh& skin) {
  GridSpec cells = grid;
  cells.width = grid.width * kVoxelBrick;
  cells.dims = (grid.dims + (kVoxelBrick - 1)) / kVoxelBrick;
  const std::array<uint64_t, 3> n = voxelize_skin_bricks(cells, skin).counts();
  return n[size_t(VoxelClass::Interior)] + n[size_t(VoxelClass::Boundary)];
}

DistanceNeed distance_need(uint64_t bricks, int labels_k) {
  // Per brick (anatomic_distance_gpu.cpp, Solver): slot classes and one bone's field (64 x 4 bytes each),
  // the brick's class, its 27-neighbour table, the two active lists, stamps and visit flags (4 bytes each
  // per bone).
  const uint64_t field = bricks * kVoxelBrickVoxels * 4;
  DistanceNeed n{field, 2 * field + bricks * (4 + 27 * 4 + 2 * 4 + 4 + 4), 0};
  if (labels_k > 0) {
    // nearest_bones_gpu.cpp, NearestSolver: K - 1 more fields in a group of K bones (and their lists, stamps
    // and visit flags), rows of K distance and K bone words per voxel, the K-th label's distance per slot,
    // the slot of every voxel and the list of the voxels a group reached (at most one word per voxel each)
    const uint64_t k = uint64_t(labels_k), slots = bricks * kVoxelBrickVoxels;
    n.labels = 2 * slots * k * 4 + slots * 4;
    n.total += (k - 1) * (field + bricks * (2 * 4 + 4 + 4)) + n.labels + 2 * slots * 4;
  }
  return n;
}

BindDeviceNeed bind_device_need(const DeviceInfo& info, const TriMesh& skin, int resolution, int labels_k) {
  BindDeviceNeed n;
  n.labels_k = labels_k;
  n.grid = make_grid(skin.bbox_min(), skin.bbox_max(), resolution);
  n.voxelizer = voxelizer_need(n.grid, info.max_storage_buffer_range);
  n.bricks = estimate_bricks(n.grid, skin);
  n.distance = distance_need(n.bricks, labels_k);
  return n;
}

namespace {

uint64_t device_heap(const DeviceInfo& info) {
  uint64_t heap = 0;
  for (const auto& h : info.heaps)
    if (h.device_local) heap = std::max(heap, h.size);
  return heap;
}

bool fits(const DeviceInfo& info, const BindDeviceNeed& n) {
  return n.binding() <= info.max_storage_buffer_range && n.total() <= device_heap(info);
}

// The largest resolution below `resolution` (which does not fit, with `bricks`) that fits, or 0. Bricks
// grow about as the cube of the resolution: the first guess scales it by the cube root of the bricks
// that fit, then a bisection between a resolution that fits and one that does not, on the estimates.
int largest_fitting(const DeviceInfo& info, const TriMesh& skin, int resolution, uint64_t bricks, int labels_k) {
  const uint64_t most = std::min<uint64_t>(info.max_storage_buffer_range / (kVoxelBrickVoxels * 4),
                                           device_heap(info) / std::max<uint64_t>(1, distance_need(1, labels_k).total));
  int bad = resolution, good = 0;
  int r = std::clamp(int(double(resolution) * std::cbrt(double(most) / double(std::max<uint64_t>(1, bricks)))), 8,
                     resolution - 1);
  for (int tries = 0; tries < 12 && bad - good > 1; ++tries) {
    if (fits(info, bind_device_need(info, skin, r, labels_k)))
      good = r;
    else
      bad = r;
    if (good == 0)
      r = std::max(8, int(r * 0.9));  // still none that fits: go down
    else
      r = (good + bad) / 2;
    if (good == 0 && bad == 8) break;
  }
  return good;
}

}  // namespace

void check_bind_fits(const VulkanContext& ctx, const TriMesh& skin, int resolution, int labels_k) {
  const DeviceInfo& info = ctx.info();
  const BindDeviceNeed need = bind_device_need(info, skin, resolution, labels_k);
  if (fits(info, need)) return;
  const int largest = largest_fitting(info, skin, resolution, need.bricks, labels_k);
  const std::string labels = labels_k > 0 ? ", of which " + mib(need.distance.labels) + " the labels of the " +
                                                std::to_string(labels_k) + " nearest bones per voxel"
                                          : std::string();
  const GridSpec& g = need.grid;
  fail(ErrorKind::Device,
       "resolution " + std::to_string(resolution) + " gives a " + std::to_string(g.dims.x) + "x" +
           std::to_string(g.dims.y) + "x" + std::to_string(g.dims.z) + " grid for which the GPU needs " +
           mib(need.total()) + " on " + info.name + " (voxelizer " + mib(need.voxelizer.total) +
           ", anatomic distance about " + mib(need.distance.total) + " for about " + std::to_string(need.bricks) +
           " bricks of 4^3 voxels" + labels + "; " + mib(need.binding()) + " in one binding); the device has " +
           mib(device_heap(info)) + " and binds " + mib(info.max_storage_buffer_range) +
           " at once. The largest resolution that fits is " +
           (largest ? std::to_string(largest) : std::string("below 8")) +
           (labels_k > 0 ? "; or bind with --candidates 0 or --device cpu" : "; or bind with --device cpu"));
}

}  // namespace aiw
