#include "pipeline/path_choice.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/grid.hpp"
#include "pipeline/skin_groups.hpp"
#include "vk/vk_context.hpp"

namespace aiw {
namespace {

// The most voxels of the grid of any group of skins bound together (pipeline/skin_groups.hpp: one grid over
// the skins of one skeleton) at `resolution` (0 when no primitive is skinned).
int64_t largest_grid_voxels(const GltfDocument& doc, int resolution) {
  int64_t most = 0;
  for (const SkinGroup& group : group_skins(doc)) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const SkinnedPrimitive& p : doc.primitives) {
      if (group.position_of(p.skin) < 0) continue;
      for (const auto& v : p.positions) lo = glm::min(lo, glm::dvec3(v)), hi = glm::max(hi, glm::dvec3(v));
    }
    if (!(lo.x <= hi.x)) continue;
    try {
      most = std::max(most, make_grid(lo, hi, resolution).count());
    } catch (const Error&) {
      // a degenerate box: the bind itself reports it with the file and skin
    }
  }
  return most;
}

std::string mvoxels(int64_t n) {
  const int64_t tenths = (n * 10 + (1 << 19)) >> 20;
  return std::to_string(tenths / 10) + "." + std::to_string(tenths % 10) + " M";
}

}  // namespace

PathChoice choose_path(const GltfDocument& doc, int resolution, const VulkanContext* device, bool forced,
                       const std::string& cpu_only, LavapipeCrossover crossover) {
  if (!device) return {false, "CPU reference (no Vulkan device, or --device cpu)"};
  const DeviceInfo& info = device->info();
  const std::string name = info.name + " (" + info.type + ")";
  if (forced) return {true, "Vulkan device " + name + " (--device gpu or --verify)"};
  if (!cpu_only.empty()) return {false, "CPU reference: " + cpu_only};
  if (info.type != "CPU") return {true, "Vulkan device " + name + ": a GPU"};
  const std::string cpu = "CPU reference: the only Vulkan device, " + name + ", runs on the CPU";
  const std::string force = "; --device gpu forces it";
  const std::string what = std::string(" for ") + crossover.what;
  if (crossover.voxels == LavapipeCrossover::kNever)
    return {false, cpu + ", and the CPU reference was faster" + what +
                       " on every grid measured (benchmarks/RESULTS.md)" + force};
  const int64_t voxels = largest_grid_voxels(doc, resolution);
  const std::string figures = "the grid has " + mvoxels(voxels) + " voxels, the crossover measured on lavapipe is " +
                              mvoxels(crossover.voxels) + what + " (benchmarks/RESULTS.md)";
  if (voxels >= crossover.voxels)
    return {true, "Vulkan device " + name + ", a CPU device: " + figures + "; --device cpu forces the CPU"};
  return {false, cpu + " and " + figures + force};
}

}  // namespace aiw
