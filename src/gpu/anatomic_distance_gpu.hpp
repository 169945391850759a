// The anatomic distance of Eq. 1 on the GPU: the twin of anatomic_distance_dijkstra
// (src/cpu/anatomic_distance.hpp), with the same contract and the same values, exactly (==).
//
// Method: a block Fast Iterative Method (Jeong & Whitaker, "A Fast Iterative Method for Eikonal
// Equations", SIAM J. Sci. Comput. 2008) adapted to the exact integer graph metric. The graph is cut
// into bricks of 4^3 voxels, of which only those holding a traversable voxel are stored
// (src/gpu/brick_layout.hpp). A list of active (brick, bone) entries, first the bricks around the
// sources, is worked off pass after pass on the device: shaders/anatomic_distance_relax.comp relaxes each
// entry's brick in registers (pull update d[v] = min(d[v], d[u] + cost), Gauss-Seidel sweeps until
// it settles), shaders/anatomic_distance_mark.comp then lists the neighbouring bricks that the new values can
// still improve, shaders/anatomic_distance_finalize.comp turns the new list's length into the next indirect
// dispatch. The host records batches of passes and reads the list length once per batch. The update
// is monotone and every value is the length of a real path, so when no brick is listed the field is
// the unique fixed point, the shortest-path field: Dijkstra's, whatever order the device ran the
// updates in. Several bones share the passes (a group), as many as the storage-buffer range allows
// (at most 64); the work follows the fronts, about 1.2 brick visits per brick and bone on a body.
//
// Errors: aiw::Error(Internal) for inconsistent inputs (as the CPU twin), Error(Usage) for a
// neighbourhood other than 6/26, Error(Bind) when a distance would overflow (the GPU keeps
// 0xFFFFFFFE as its "not reached yet" mark, so it refuses any candidate >= 2^32 - 2 among each
// voxel's best ones; the CPU refuses any relaxed edge >= 2^32 - 1: for fields within a step of
// 2^32 units, about a million voxel widths, the two may disagree on whether to throw),
// Error(Device) when the graph does not fit the device (one bone's field over the storage-buffer
// range, or the heap) or Vulkan fails.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cpu/anatomic_distance.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

// Tuning knobs; the defaults are what the measurements chose. Tests use them to force rare paths.
struct GpuDistanceOptions {
  uint32_t bones_per_group = 0;       // bones solved in the same passes; 0: as many as fit (at most 64)
  uint32_t local_iterations = 8;      // rounds (a forward and a backward sweep) per brick visit, 1..16
  uint32_t max_groups_x = 0;          // workgroups per row of a 2D indirect dispatch; 0: the device limit
  uint64_t label_chunk_voxels = 0;    // K-nearest label rows bound at once (a multiple of 1024); 0: all that fit
  std::function<void()> after_batch;  // called after each batch of passes (nothing in flight); may throw to stop
};

struct GpuDistanceStats {
  uint32_t bones = 0;
  uint32_t bone_groups = 0;               // groups of bones solved in the same passes
  uint32_t bricks = 0;                    // bricks holding a traversable voxel
  uint64_t passes = 0;                    // relaxation passes with a non-empty active list, over all groups
  uint64_t brick_visits = 0;              // (brick, bone) workgroups run
  uint64_t voxel_updates = 0;             // voxel distances lowered (one per voxel per visit that lowered it)
  uint32_t max_active = 0;                // longest active list of a pass
  std::vector<uint32_t> active_per_pass;  // active (brick, bone) entries of each pass, groups in order
  double device_ms = 0;                   // GPU time of the relaxation passes (timestamps)
  double wall_ms = 0;                     // the whole call: layout, uploads, passes, read-back
  std::string summary() const;            // one line
};

// For each bone of the problem, the distance at each compact voxel, equal (==) to
// anatomic_distance_dijkstra(problem, bone).
std::vector<std::vector<uint32_t>> anatomic_distance_gpu(VulkanContext& ctx, const DistanceProblem& problem,
                                                         GpuDistanceStats* stats = nullptr,
                                                         const GpuDistanceOptions& options = {});

// The same solve, returning only the distances at `sample_voxels` (a compact voxel per skin vertex, or
// -1): row-major vertices x bones, result[v * bones + b]; kUnreached where unreached or sample < 0.
std::vector<uint32_t> anatomic_distance_gpu_sampled(VulkanContext& ctx, const DistanceProblem& problem,
                                                    const std::vector<int32_t>& sample_voxels,
                                                    GpuDistanceStats* stats = nullptr,
                                                    const GpuDistanceOptions& options = {});

}  // namespace aiw
