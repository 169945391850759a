// The K nearest bones of every voxel under Eq. 1 on the GPU: the twin of nearest_bones_pruned (and so of the
// reference nearest_bones, src/cpu/nearest_bones.hpp), with the same labels, exactly (==).
//
// Method: the brick relaxation of anatomic_distance_gpu.hpp over groups of bones, metric group after metric
// group (bones with identical step costs; each in the order of src/cpu/pruning_order.hpp), with every
// voxel's K best labels (distance, bone) kept on the device. After each group of bones,
// shaders/nearest_bones_merge.comp adds their fields to the rows and records the distance of each voxel's
// K-th best label; the next groups' relaxation (shaders/anatomic_distance_relax.comp with PRUNE) does not
// lower a voxel to a value above it (a value equal to it passes: that prunes a little less than the CPU's
// (distance, bone) test and keeps the labels the same). Every value is the length of a real path, and a
// bone among a voxel's K nearest is among the K nearest of every voxel on its shortest path there, so that
// path is never pruned and the bone arrives with its exact distance (src/cpu/nearest_bones_pruned.hpp); the
// rows end as the K smallest (D_b(v), b), whatever order the device ran the updates in. Metric groups do not
// prune each other; their K best are merged per voxel on the host (merge_nearest_groups).
//
// The label rows of all voxels need not fit one storage-buffer binding (lavapipe: 128 MiB, about 4 M traversable
// voxels at K = 8): the merge and the read-out bind them one chunk of voxels at a time.
//
// Errors: as anatomic_distance_gpu (Error(Device) when one bone's field does not fit one binding, or the
// buffers the device), Error(Usage) for K above kMaxCandidatesGpu.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu/nearest_bones.hpp"
#include "gpu/anatomic_distance_gpu.hpp"

namespace aiw {

// The K nearest bones of every compact voxel (K = problem.candidates, 1 <= K), equal to
// nearest_bones(problem, K, threads). options.bones_per_group 0: K bones per group of passes.
NearestBones nearest_bones_gpu(VulkanContext& ctx, const DistanceProblem& problem, GpuDistanceStats* stats = nullptr,
                               const GpuDistanceOptions& options = {});

// The same labels at `sample_voxels` only (a compact voxel per skin vertex, or -1: no label): row v of the
// result is the K nearest of voxel sample_voxels[v].
NearestBones nearest_bones_gpu_sampled(VulkanContext& ctx, const DistanceProblem& problem,
                                       const std::vector<int32_t>& sample_voxels, GpuDistanceStats* stats = nullptr,
                                       const GpuDistanceOptions& options = {});

}  // namespace aiw
