// The anatomic distance of Eq. 1 on the GPU: the twin of anatomic_distance_dijkstra
// (src/cpu/anatomic_distance.hpp), with the same contract and the same values, exactly (==).
//
// Method: a block Fast Iterative Method (Jeong & Whitaker, "A Fast Iterative Method for Eikonal
// Equations", SIAM J. Sci. Comput. 2008) adapted to the exact integer graph metric: the graph is cut
// into bricks of 4^3 voxels (src/gpu/brick_layout.hpp); a list of active (brick, bone) entries is
// relaxed pass after pass by shaders/distance_relax.comp (pull update d[v] = min(d[v], d[u] + cost),
// iterated inside the brick in shared memory), which builds the next list on the GPU; the passes run
// by indirect dispatch and the host reads the list length once per batch of passes. The update is
// monotone and every value is the length of a real path, so the fixed point the passes reach is the
// unique shortest-path field: Dijkstra's. Several bones run in the same passes (a group), as many as
// the device's storage-buffer range allows for their distance fields.
//
// Errors: aiw::Error(Internal) for inconsistent inputs (as the CPU twin), Error(Usage) for a
// neighbourhood other than 6/26, Error(Bind) when a distance would overflow 32 bits (the GPU checks
// each voxel's best candidate; the CPU checks every relaxed edge, so for fields within a step of
// 2^32 units the two may disagree on whether to throw), Error(Device) when the graph does not fit
// the device (one bone's field over the storage-buffer range or the heap) or Vulkan fails.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cpu/anatomic_distance.hpp"
#include "gpu/vk_context.hpp"

namespace aiw {

struct GpuDistanceStats {
  uint32_t bones = 0;
  uint32_t bone_groups = 0;      // groups of bones solved in the same passes
  uint32_t bricks = 0;           // bricks holding a traversable voxel
  uint64_t passes = 0;           // relaxation passes with a non-empty active list, over all groups
  uint64_t brick_visits = 0;     // (brick, bone) workgroups run
  uint64_t voxel_updates = 0;    // voxel distances lowered (one per voxel per visit that lowered it)
  uint32_t max_active = 0;       // longest active list of a pass
  std::vector<uint32_t> active_per_pass;  // active (brick, bone) entries of each pass, groups in order
  double device_ms = 0;          // GPU time of the relaxation passes (timestamps)
  double wall_ms = 0;            // the whole call: layout, uploads, passes, read-back
  std::string summary() const;   // one line
};

// For each problem (one per bone; same graph and neighbourhood), the distance at each compact voxel,
// equal (==) to anatomic_distance_dijkstra with the same graph, neighbors, class_costs and sources.
std::vector<std::vector<uint32_t>> anatomic_distance_gpu(
    VulkanContext& ctx, const TraversalGraph& graph, int neighbors,
    const std::vector<std::vector<std::array<uint32_t, 3>>>& class_costs_per_bone,
    const std::vector<std::vector<uint32_t>>& sources_per_bone, GpuDistanceStats* stats = nullptr);

// The same solve, returning only the distances at `sample_voxels` (a compact voxel per skin vertex, or
// -1): row-major vertices x bones, result[v * bones + b]; kUnreached where unreached or sample < 0.
std::vector<uint32_t> anatomic_distance_gpu_sampled(
    VulkanContext& ctx, const TraversalGraph& graph, int neighbors,
    const std::vector<std::vector<std::array<uint32_t, 3>>>& class_costs_per_bone,
    const std::vector<std::vector<uint32_t>>& sources_per_bone, const std::vector<int32_t>& sample_voxels,
    GpuDistanceStats* stats = nullptr);

}  // namespace aiw
