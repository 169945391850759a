// Where the heavy stages of a bind run. The bind (pipeline/bind.cpp) asks one Backend for each of them
// and never asks which one it has; which one is chosen once, in make_backend:
//   - the CPU reference (cpu/: voxelize, Dijkstra, Eq. 2 in doubles), the specification;
//   - the Vulkan device (gpu/: the same results, bit for bit, from compute kernels);
//   - the verifying backend (--verify): the Vulkan device, with every result also computed on the CPU
//     and compared; the first difference throws aiw::Error(Internal) naming the voxel or vertex.
// Every stage adds the device time of its kernels (GPU timestamps) to `device_ms`; the CPU adds 0.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "core/voxel_bricks.hpp"
#include "cpu/voxelize.hpp"
#include "cpu/weights.hpp"
#include "pipeline/solve.hpp"

namespace aiw {

class VulkanContext;

class Backend {
 public:
  virtual ~Backend() = default;
  // True when the stages run on a Vulkan device (the report then gives their device time).
  virtual bool on_device() const = 0;
  // Throws Error(Device) before any work when the bind of `skin` at `resolution` cannot fit the device
  // (gpu/device_need.hpp), counting the labels of the `labels_k` nearest bones per voxel where the distance
  // stage may keep them (0: every bone's field); on the CPU Error(Bind) when those labels would not fit the
  // machine's memory (pipeline/host_need.hpp).
  virtual void check_fits(const TriMesh& skin, int resolution, int labels_k) const = 0;
  // Stage 1 for the skin: Exterior / Interior / Boundary per voxel, stored as bricks.
  virtual VoxelBricks voxelize_skin(const GridSpec& grid, const TriMesh& mesh, Progress& progress,
                                    double& device_ms) = 0;
  // The occupancy of a bone or muscle mesh on its window of the grid; `what` names it in errors.
  virtual WindowOccupancy voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh, const std::string& what,
                                             double& device_ms) = 0;
  // Eq. 1 for every bone of `problem`, sampled at `sample` (a compact voxel per vertex, or -1);
  // `bone_names` name the bones in errors.
  virtual SolveOutput solve_distances(const DistanceProblem& problem, const std::vector<int32_t>& sample,
                                      const std::vector<std::string>& bone_names, Progress& progress,
                                      double& device_ms) = 0;
  // Eq. 2 from the sampled distances (weights_from_fixed_point's contract; `tail` empty or one per vertex).
  virtual std::vector<VertexWeights> weights(const std::vector<uint32_t>& sampled, const std::vector<double>& offsets,
                                             const std::vector<double>& tail, int bones, const WeightOptions& options,
                                             double& device_ms) = 0;
};

// The CPU reference with `threads` workers for the distance (bones in parallel).
std::unique_ptr<Backend> make_cpu_backend(int threads);
// The Vulkan device `ctx` (it must outlive the backend).
std::unique_ptr<Backend> make_vulkan_backend(VulkanContext& ctx);
// The Vulkan device, checked against the CPU reference (with `threads` workers) at every stage.
std::unique_ptr<Backend> make_verifying_backend(VulkanContext& ctx, int threads);

// The one place that chooses: the CPU without a device, the device, or with `verify` both.
std::unique_ptr<Backend> make_backend(VulkanContext* gpu, bool verify, int threads);

}  // namespace aiw
