// Eq. 2 and the top-K selection on the Vulkan device: the twin of weights_from_fixed_point
// (cpu/weights.hpp), taking the distances as the distance stage leaves them (fixed point per vertex and
// bone, plus each vertex's offset from its voxel centre in voxel widths) and giving the same weights,
// bit for bit (shaders/weights_topk.comp computes in doubles in the CPU's order). Needs shaderFloat64.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/weights.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

struct GpuWeightsStats {
  double device_ms = 0;  // GPU time of the kernel (timestamps; 0 without them)
  double wall_ms = 0;    // the whole call: uploads, kernel, read-back
};

// distances: row-major vertices x bones in fixed-point units (kUnreached where unreached); offsets: per
// vertex. Throws aiw::Error(Bind) for a vertex no bone reaches (as the CPU), Error(Device) when the device
// has no 64-bit floats.
std::vector<VertexWeights> weights_from_distances_gpu(VulkanContext& ctx, const std::vector<uint32_t>& distances,
                                                      const std::vector<double>& offsets, int bones,
                                                      const WeightOptions& options, GpuWeightsStats* stats = nullptr,
                                                      const std::vector<double>& tail = {});

}  // namespace aiw
