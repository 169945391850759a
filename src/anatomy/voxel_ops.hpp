// Operations on dense voxel grids (x fastest, then y, then z, as GridSpec::index): exact Euclidean
// distance transforms, morphological closing, cavity filling, signed distance, Gaussian blur and
// trilinear sampling. Used to turn a union of bone and muscle occupancies into a smooth skin.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace aiw {

struct VoxelBlock {
  glm::ivec3 dims{0};
  size_t count() const { return size_t(dims.x) * size_t(dims.y) * size_t(dims.z); }
  size_t index(int x, int y, int z) const {
    return size_t(x) + size_t(dims.x) * (size_t(y) + size_t(dims.y) * size_t(z));
  }
};

// Squared Euclidean distance, in voxel widths squared, from every voxel centre to the nearest voxel
// centre with mask != 0 (0 on the mask; a huge value, 1e20, when the mask is empty). Exact: the
// separable lower-envelope algorithm of Felzenszwalb and Huttenlocher (2012).
std::vector<float> squared_distance_transform(const VoxelBlock& block, const std::vector<uint8_t>& mask,
                                              int threads = 0);

// Voxels within `radius` voxel widths of the mask (Euclidean ball), and the morphological closing
// (dilate by `radius`, then erode by `radius`): fills gaps and dents narrower than about 2·radius.
std::vector<uint8_t> dilate(const VoxelBlock& block, const std::vector<uint8_t>& mask, double radius, int threads = 0);
std::vector<uint8_t> close_mask(const VoxelBlock& block, const std::vector<uint8_t>& mask, double radius,
                                int threads = 0);

// Fills every empty region that cannot be reached from the block's border through empty voxels
// (6-connected): enclosed cavities become solid. Returns the number of voxels filled.
size_t fill_cavities(const VoxelBlock& block, std::vector<uint8_t>& mask);

// Signed distance to the boundary of the solid, in voxel widths: about +d outside, −d inside, 0 on the
// faces between solid and empty voxels (distance between voxel centres minus one half).
std::vector<float> signed_distance(const VoxelBlock& block, const std::vector<uint8_t>& solid, int threads = 0);

// Separable Gaussian blur with standard deviation `sigma` voxels (kernel cut at 3σ; the border value
// is repeated beyond the block). sigma <= 0 leaves the field unchanged.
void gaussian_blur(const VoxelBlock& block, std::vector<float>& field, double sigma, int threads = 0);

// Trilinear interpolation of a field sampled at voxel centres; p in voxel coordinates (voxel (i,j,k)'s
// centre is at (i,j,k)); clamped to the block.
float sample_trilinear(const VoxelBlock& block, const std::vector<float>& field, const glm::dvec3& p);

}  // namespace aiw
