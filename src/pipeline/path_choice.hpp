// Which path a bind with `--device auto` takes (issue #12 item 1): the faster one on this machine.
//
//   - no Vulkan device, or --device cpu: the CPU reference;
//   - --device gpu or --verify: the Vulkan device, whatever it is;
//   - auto with a discrete, integrated or virtual GPU: the device;
//   - auto with only a CPU Vulkan device (lavapipe, VK_PHYSICAL_DEVICE_TYPE_CPU): the device runs the
//     shaders on the same cores as the CPU reference, and its voxelizers (the skin's and the anatomy's) take
//     2.4-7x the CPU's time there, so the device wins only where the relaxation saves more than that in the
//     distance stage: on large grids where every bone's whole field is solved. The CPU reference for the
//     K nearest bones (the heat weights from 16 bones: the pruned Dijkstra gains more from K than the
//     relaxation) and for binds with anatomy (the muscles and bones voxelized too) at every size; for every
//     bone's field, the CPU below a crossover in grid voxels (the largest grid of the skins bound together)
//     and the device from there. The figures are what aiw_bench measured on the 2-core developer machine
//     (benchmarks/RESULTS.md section 19).
// Both paths give byte-identical outputs, so the choice changes only the time.
#pragma once
#include <cstdint>
#include <string>

#include "io/gltf_io.hpp"

namespace aiw {

class VulkanContext;

// When a CPU Vulkan device (lavapipe) binds faster than the CPU reference on the developer machine, for one kind
// of bind (`what`): from `voxels` grid voxels (dims.x * dims.y * dims.z of the largest grid of skins bound
// together), or never (kNever: the CPU won every measured grid). benchmarks/RESULTS.md section 19.
struct LavapipeCrossover {
  static constexpr int64_t kNever = -1;
  int64_t voxels;
  const char* what;
};
constexpr LavapipeCrossover kLavapipeEveryBone{int64_t(32) << 20, "every bone's field"};
constexpr LavapipeCrossover kLavapipeNearest{LavapipeCrossover::kNever, "the K nearest bones"};
constexpr LavapipeCrossover kLavapipeAnatomy{LavapipeCrossover::kNever, "a bind with anatomy"};

struct PathChoice {
  bool gpu = false;    // run the stages on the Vulkan device
  std::string reason;  // one line for stderr and the report ("path": ..., "reason": ...)
};

// `device`: the Vulkan device opened for the bind (null: none); `forced`: --device gpu or --verify;
// `cpu_only`: when not empty, why an option of the bind runs on the CPU reference only (auto then takes
// the CPU); `crossover`: when lavapipe is taken (one of the three above). Reads only the
// skins' bounding boxes, grouped as the bind groups them (make_grid at `resolution`).
PathChoice choose_path(const GltfDocument& doc, int resolution, const VulkanContext* device, bool forced,
                       const std::string& cpu_only = {}, LavapipeCrossover crossover = kLavapipeEveryBone);

}  // namespace aiw
