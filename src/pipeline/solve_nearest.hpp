// The distance stage with --candidates K below the bone count (pipeline/solve.hpp calls these): per vertex
// only its sample voxel's K nearest bones (cpu/nearest_bones_pruned.hpp on the CPU, gpu/nearest_bones_gpu.hpp
// on the device), every other bone unreached.
#pragma once
#include <string>
#include <vector>

#include "pipeline/solve.hpp"

namespace aiw {

SolveOutput solve_nearest_cpu(const DistanceProblem& problem, const std::vector<int32_t>& sample, int threads,
                              Progress& progress);
SolveOutput solve_nearest_gpu(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                              Progress& progress);
// Both paths on every voxel; throws aiw::Error(Internal) naming the voxel, slot and both labels of the first
// difference. Returns the CPU result with the GPU's figures.
SolveOutput verify_nearest(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                           int threads, const std::vector<std::string>& bone_names, Progress& progress);

}  // namespace aiw
