// The verifying backend (--verify): each stage on the Vulkan device and on the CPU reference, compared
// bit for bit; the first difference throws aiw::Error(Internal) naming where. Results are the device's
// (the distances: the CPU's, equal to the device's at every voxel once verified).
#include <algorithm>
#include <climits>
#include <cstring>

#include "core/error.hpp"
#include "pipeline/backend.hpp"

namespace aiw {
namespace {

// The first voxel where the GPU grid differs from the CPU's.
template <class T>
void verify_grid(const GridSpec& grid, const std::vector<T>& gpu, const std::vector<T>& cpu, const std::string& what) {
  for (size_t i = 0; i < cpu.size(); ++i)
    if (gpu[i] != cpu[i]) {
      const glm::ivec3 c = grid.coord(int64_t(i));
      fail(ErrorKind::Internal, "--verify: the GPU and CPU voxelizations of " + what + " differ at voxel (" +
                                    std::to_string(c.x) + ", " + std::to_string(c.y) + ", " + std::to_string(c.z) +
                                    "): GPU " + std::to_string(int(gpu[i])) + ", CPU " + std::to_string(int(cpu[i])));
    }
}

// The first voxel where the GPU skin classes (bricks) differ from the CPU's.
void verify_bricks(const VoxelBricks& gpu, const VoxelBricks& cpu) {
  if (gpu.cell_of_brick == cpu.cell_of_brick && gpu.boundary == cpu.boundary && gpu.interior == cpu.interior) return;
  for (size_t ib = 0, jb = 0; ib < gpu.bricks() || jb < cpu.bricks();) {
    const int64_t cell = std::min(ib < gpu.bricks() ? gpu.cell_of_brick[ib] : INT64_MAX,
                                  jb < cpu.bricks() ? cpu.cell_of_brick[jb] : INT64_MAX);
    const glm::ivec3 c0 = glm::ivec3(int(cell % cpu.cells.x), int(cell / cpu.cells.x % cpu.cells.y),
                                     int(cell / (int64_t(cpu.cells.x) * cpu.cells.y))) *
                          kVoxelBrick;
    for (int bit = 0; bit < kVoxelBrickVoxels; ++bit) {
      const glm::ivec3 c = c0 + glm::ivec3(bit & 3, (bit >> 2) & 3, bit >> 4);
      if (gpu.at(c) != cpu.at(c))
        fail(ErrorKind::Internal, "--verify: the GPU and CPU voxelizations of the skin differ at voxel (" +
                                      std::to_string(c.x) + ", " + std::to_string(c.y) + ", " + std::to_string(c.z) +
                                      "): GPU " + std::to_string(int(gpu.at(c))) + ", CPU " +
                                      std::to_string(int(cpu.at(c))));
    }
    ib += ib < gpu.bricks() && gpu.cell_of_brick[ib] == cell;
    jb += jb < cpu.bricks() && cpu.cell_of_brick[jb] == cell;
  }
}

// The GPU weights must equal the CPU's bit for bit.
void verify_weights(const std::vector<VertexWeights>& gpu, const std::vector<VertexWeights>& cpu) {
  for (size_t v = 0; v < cpu.size(); ++v) {
    bool same = gpu[v].count == cpu[v].count;
    for (int i = 0; same && i < cpu[v].count; ++i)
      same = gpu[v].bone[i] == cpu[v].bone[i] && std::memcmp(&gpu[v].weight[i], &cpu[v].weight[i], 4) == 0;
    if (!same)
      fail(ErrorKind::Internal, "--verify: the GPU and CPU weights differ at welded vertex " + std::to_string(v) +
                                    " (GPU " + std::to_string(gpu[v].count) + " influences, first weight " +
                                    std::to_string(gpu[v].weight[0]) + "; CPU " + std::to_string(cpu[v].count) + ", " +
                                    std::to_string(cpu[v].weight[0]) + ")");
  }
}

class VerifyingBackend final : public Backend {
 public:
  VerifyingBackend(VulkanContext& ctx, int threads) : ctx_(ctx), device_(make_vulkan_backend(ctx)), threads_(threads) {}
  bool on_device() const override { return true; }
  void check_fits(const TriMesh& skin, int resolution, int labels_k) const override {
    device_->check_fits(skin, resolution, labels_k);
  }
  VoxelBricks voxelize_skin(const GridSpec& grid, const TriMesh& mesh, Progress& progress, double& device_ms) override {
    VoxelBricks cls = device_->voxelize_skin(grid, mesh, progress, device_ms);
    verify_bricks(cls, voxelize_skin_bricks(grid, mesh));
    return cls;
  }
  WindowOccupancy voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh, const std::string& what,
                                     double& device_ms) override {
    WindowOccupancy occ = device_->voxelize_occupancy(grid, mesh, what, device_ms);
    const WindowOccupancy cpu = voxelize_occupancy_window(grid, mesh);
    if (occ.first != cpu.first || occ.dims != cpu.dims)
      fail(ErrorKind::Internal, "--verify: the GPU and CPU voxelizations of " + what + " cover different windows");
    verify_grid(GridSpec{grid.origin, grid.width, occ.dims}, occ.values, cpu.values, what + " (window-relative voxel)");
    return occ;
  }
  SolveOutput solve_distances(const DistanceProblem& problem, const std::vector<int32_t>& sample,
                              const std::vector<std::string>& bone_names, Progress& progress,
                              double& device_ms) override {
    SolveOutput out = verify_distances(ctx_, problem, sample, threads_, bone_names, progress);
    device_ms += out.device_ms;
    return out;
  }
  std::vector<VertexWeights> weights(const std::vector<uint32_t>& sampled, const std::vector<double>& offsets,
                                     const std::vector<double>& tail, int bones, const WeightOptions& options,
                                     double& device_ms) override {
    std::vector<VertexWeights> vw = device_->weights(sampled, offsets, tail, bones, options, device_ms);
    verify_weights(vw, weights_from_fixed_point(sampled, offsets, bones, options, tail));
    return vw;
  }

 private:
  VulkanContext& ctx_;
  std::unique_ptr<Backend> device_;
  int threads_;
};

}  // namespace

std::unique_ptr<Backend> make_verifying_backend(VulkanContext& ctx, int threads) {
  return std::make_unique<VerifyingBackend>(ctx, std::max(1, threads));
}

}  // namespace aiw
