// Which path a bind with `--device auto` takes (issue #12 item 1): the faster one on this machine.
//
//   - no Vulkan device, or --device cpu: the CPU reference;
//   - --device gpu or --verify: the Vulkan device, whatever it is;
//   - auto with a discrete, integrated or virtual GPU: the device;
//   - auto with only a CPU Vulkan device (lavapipe, VK_PHYSICAL_DEVICE_TYPE_CPU): the device runs the
//     shaders on the same cores as the CPU reference, so it wins only where the parallel relaxation does
//     less work than Dijkstra, on large grids. The CPU reference below a crossover in grid voxels (the
//     largest grid of the skins bound together), the device from there on: kLavapipeCrossoverVoxels when the distance
//     stage solves every bone's field, kLavapipeCrossoverVoxelsNearest when it solves the K nearest bones for the heat
//     weights (the CPU's pruned Dijkstra gains more from K than the relaxation does). The figures are the crossovers
//     aiw_bench measured on the 2-core developer machine (benchmarks/RESULTS.md, "Which path --device auto takes" and
//     sections 15 and 16).
// Both paths give byte-identical outputs, so the choice changes only the time.
#pragma once
#include <cstdint>
#include <string>

#include "io/gltf_io.hpp"

namespace aiw {

class VulkanContext;

// Grid voxels (dims.x * dims.y * dims.z of the largest grid of skins bound together) from which a CPU Vulkan device
// (lavapipe) binds faster than the CPU reference on the developer machine: benchmarks/RESULTS.md.
constexpr int64_t kLavapipeCrossoverVoxels = int64_t(10) << 20;
constexpr int64_t kLavapipeCrossoverVoxelsNearest = int64_t(16) << 20;  // heat weights from the K nearest

struct PathChoice {
  bool gpu = false;    // run the stages on the Vulkan device
  std::string reason;  // one line for stderr and the report ("path": ..., "reason": ...)
};

// `device`: the Vulkan device opened for the bind (null: none); `forced`: --device gpu or --verify;
// `cpu_only`: when not empty, why an option of the bind runs on the CPU reference only (auto then takes
// the CPU); `crossover`: the grid voxels from which lavapipe is taken (one of the two above). Reads only the
// skins' bounding boxes, grouped as the bind groups them (make_grid at `resolution`).
PathChoice choose_path(const GltfDocument& doc, int resolution, const VulkanContext* device, bool forced,
                       const std::string& cpu_only = {}, int64_t crossover = kLavapipeCrossoverVoxels);

}  // namespace aiw
