// The CPU reference backend, and make_backend: the one place where a bind's path is chosen.
#include "pipeline/backend.hpp"

#include <algorithm>

#include "pipeline/host_need.hpp"

namespace aiw {
namespace {

class CpuBackend final : public Backend {
 public:
  explicit CpuBackend(int threads) : threads_(threads) {}
  bool on_device() const override { return false; }
  void check_fits(const TriMesh& skin, int resolution, int labels_k) const override {
    check_host_fits(skin, resolution, labels_k, threads_);
  }
  VoxelBricks voxelize_skin(const GridSpec& grid, const TriMesh& mesh, Progress& progress, double&) override {
    return voxelize_skin_bricks(grid, mesh, [&](double f) { progress.update(f); });
  }
  WindowOccupancy voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh, const std::string&, double&) override {
    return voxelize_occupancy_window(grid, mesh);
  }
  SolveOutput solve_distances(const DistanceProblem& problem, const std::vector<int32_t>& sample,
                              const std::vector<std::string>&, Progress& progress, double&) override {
    return solve_distances_cpu(problem, sample, threads_, progress);
  }
  std::vector<VertexWeights> weights(const std::vector<uint32_t>& sampled, const std::vector<double>& offsets,
                                     const std::vector<double>& tail, int bones, const WeightOptions& options,
                                     double&) override {
    return weights_from_fixed_point(sampled, offsets, bones, options, tail);
  }

 private:
  int threads_;
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend(int threads) { return std::make_unique<CpuBackend>(std::max(1, threads)); }

std::unique_ptr<Backend> make_backend(VulkanContext* gpu, bool verify, int threads) {
  if (!gpu) return make_cpu_backend(threads);
  return verify ? make_verifying_backend(*gpu, threads) : make_vulkan_backend(*gpu);
}

}  // namespace aiw
