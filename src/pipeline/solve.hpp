// The distance stage of a bind (Eq. 1) on either path: the CPU reference (Dijkstra per bone, bones in
// parallel) or the Vulkan device (brick relaxation, gpu/anatomic_distance_gpu.hpp), each giving every
// bone's fixed-point distance at the one voxel each vertex samples. verify_distances runs both on whole
// fields and throws naming the first voxel where they differ. The backends (pipeline/backend.hpp) call
// these.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "cpu/anatomic_distance.hpp"

namespace aiw {

class VulkanContext;
struct GpuDistanceStats;

struct SolveOutput {
  std::vector<uint32_t> sampled;  // row-major vertices x bones, kUnreached where unreached
  std::vector<int64_t> reached;   // per bone: reached voxels, -1 where the path does not count them
  // --candidates K (solve_nearest.hpp) only, else empty: per vertex the K-th label's distance at its sample
  // voxel (every bone not in `sampled` is at least that far), kUnreached where the voxel holds fewer than K
  // labels (no other bone reaches it) or the vertex has no voxel.
  std::vector<uint32_t> kth;
  nlohmann::json stats;  // path-specific figures (GPU: passes, brick visits, device ms)
  double device_ms = 0;  // GPU time of the relaxation passes (0 on the CPU)
};

// `sample`: per vertex, the compact voxel whose distances it reads (or -1).
SolveOutput solve_distances_cpu(const DistanceProblem& problem, const std::vector<int32_t>& sample, int threads,
                                Progress& progress);
SolveOutput solve_distances_gpu(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                                Progress& progress);

// Solves on both paths and compares every voxel of every bone; throws aiw::Error(Internal) naming the
// bone, voxel (grid coordinates) and both values of the first difference. Returns the CPU result, with the
// GPU's passes and device time.
SolveOutput verify_distances(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                             int threads, const std::vector<std::string>& bone_names, Progress& progress);

// The report's figures of a GPU distance solve (passes, brick visits, device ms), "algorithm" as given.
nlohmann::json gpu_solve_stats(const GpuDistanceStats& stats, const std::string& algorithm);

// What a --verify run returns once both paths agreed: the CPU result `cpu`, with `what` was compared and the
// GPU's passes and device time (verify_distances and verify_nearest).
void mark_verified(SolveOutput& cpu, const GpuDistanceStats& gpu, const std::string& what);

}  // namespace aiw
