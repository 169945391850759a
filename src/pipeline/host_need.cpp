// The CPU pre-flight of the K-nearest labels (host_need.hpp).
#include "pipeline/host_need.hpp"

#include <unistd.h>

#include <string>

#include "core/error.hpp"
#include "core/grid.hpp"
#include "core/units.hpp"
#include "core/voxel_bricks.hpp"
#include "gpu/device_need.hpp"

namespace aiw {

uint64_t nearest_host_need(uint64_t bricks, int k, int threads) {
  // per voxel: K labels and the K-th distance; per worker a distance field and settled marks for the solve and
  // for the prune's backward searches (pipeline/candidate_tail.hpp); and the rest of a bind (the graph, the
  // voxelizer's bricks), measured at 31 bytes per traversable voxel (benchmarks/RESULTS.md section 11)
  const uint64_t voxels = bricks * kVoxelBrickVoxels;
  return voxels * (uint64_t(k) * 8 + 4 + uint64_t(threads) * 2 * (4 + 1) + 31);
}

void check_host_fits(const TriMesh& skin, int resolution, int labels_k, int threads) {
  if (labels_k <= 0) return;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;  // unknown: nothing to compare with
  const uint64_t have = uint64_t(pages) * uint64_t(page);
  const GridSpec grid = make_grid(skin.bbox_min(), skin.bbox_max(), resolution);
  const uint64_t bricks = estimate_bricks(grid, skin);
  const uint64_t need = nearest_host_need(bricks, labels_k, threads);
  if (need <= have) return;
  fail(ErrorKind::Bind,
       "resolution " + std::to_string(resolution) + " gives about " + std::to_string(bricks) +
           " bricks of 4^3 voxels, whose " + std::to_string(labels_k) + " nearest bones per voxel need about " +
           mib(need) + " of memory on the CPU; the machine has " + mib(have) +
           ". Lower the resolution or --candidates (0: every bone's field, one voxel " + "array per worker)");
}

}  // namespace aiw
