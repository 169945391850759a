// The Backend the fuzz targets hand to the pre-voxel bind stages (weld_skin): the CPU's, which has no
// device limit to check. The heavy stages are not part of what the targets exercise, so reaching one
// is a bug in the target itself.
#pragma once
#include <string>
#include <vector>

#include "core/error.hpp"
#include "pipeline/backend.hpp"

namespace aiw {

class FuzzBackend final : public Backend {
 public:
  bool on_device() const override { return false; }
  void check_fits(const TriMesh&, int, int) const override {}
  VoxelBricks voxelize_skin(const GridSpec&, const TriMesh&, Progress&, double&) override { heavy(); }
  WindowOccupancy voxelize_occupancy(const GridSpec&, const TriMesh&, const std::string&, double&) override { heavy(); }
  SolveOutput solve_distances(const DistanceProblem&, const std::vector<int32_t>&, const std::vector<std::string>&,
                              Progress&, double&) override {
    heavy();
  }
  std::vector<VertexWeights> weights(const std::vector<uint32_t>&, const std::vector<double>&,
                                     const std::vector<double>&, int, const WeightOptions&, double&) override {
    heavy();
  }

 private:
  [[noreturn]] static void heavy() { fail(ErrorKind::Internal, "fuzz target: a heavy bind stage was reached"); }
};

}  // namespace aiw
