// The Vulkan backend: every heavy stage of the bind on the device (gpu/), the same results as the CPU
// reference bit for bit.
#include <algorithm>

#include "gpu/device_need.hpp"
#include "gpu/voxelize_gpu.hpp"
#include "gpu/weights_gpu.hpp"
#include "pipeline/backend.hpp"
#include "vk/vk_context.hpp"

namespace aiw {
namespace {

class VulkanBackend final : public Backend {
 public:
  explicit VulkanBackend(VulkanContext& ctx) : ctx_(ctx) {}
  bool on_device() const override { return true; }
  void check_fits(const TriMesh& skin, int resolution, int labels_k) const override {
    check_bind_fits(ctx_, skin, resolution, labels_k);
  }
  VoxelBricks voxelize_skin(const GridSpec& grid, const TriMesh& mesh, Progress& progress, double& device_ms) override {
    GpuVoxelizeStats st;
    VoxelBricks cls = voxelize_skin_bricks_gpu(ctx_, grid, mesh, &st, [&](double f) { progress.update(f); });
    device_ms += st.device_ms;
    return cls;
  }
  WindowOccupancy voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh, const std::string&,
                                     double& device_ms) override {
    GpuVoxelizeStats st;
    WindowOccupancy occ = voxelize_occupancy_window_gpu(ctx_, grid, mesh, &st);
    device_ms += st.device_ms;
    return occ;
  }
  SolveOutput solve_distances(const DistanceProblem& problem, const std::vector<int32_t>& sample,
                              const std::vector<std::string>&, Progress& progress, double& device_ms) override {
    SolveOutput out = solve_distances_gpu(ctx_, problem, sample, progress);
    device_ms += out.device_ms;
    return out;
  }
  std::vector<VertexWeights> weights(const std::vector<uint32_t>& sampled, const std::vector<double>& offsets,
                                     const std::vector<double>& tail, int bones, const WeightOptions& options,
                                     double& device_ms) override {
    GpuWeightsStats st;
    std::vector<VertexWeights> vw = weights_from_distances_gpu(ctx_, sampled, offsets, bones, options, &st, tail);
    device_ms += st.device_ms;
    return vw;
  }

 private:
  VulkanContext& ctx_;
};

}  // namespace

std::unique_ptr<Backend> make_vulkan_backend(VulkanContext& ctx) { return std::make_unique<VulkanBackend>(ctx); }

}  // namespace aiw
