// Wrapping: a skin made as an offset surface around a set of meshes (bones and muscles), for anatomy
// data that has no skin of its own (BodyParts3D).
//
//   1. voxelize the union of the meshes with voxelize_occupancy (the exact voxelizer of the bind) on
//      a fine cubic grid: `resolution` voxels along the longest axis of the union's bounding box;
//   2. close small gaps: dilate by `close_radius`, then erode by it (exact Euclidean distance
//      transforms, so the structuring element is a ball);
//   3. fill enclosed cavities (empty voxels that the grid's border cannot reach);
//   4. signed distance to the solid minus `offset`, blurred by a Gaussian of σ = `smoothing`;
//   5. marching tetrahedra on that field, sampled every two fine voxels (a closed, oriented 2-manifold
//      by construction, see isosurface.hpp);
//   6. light Taubin smoothing (`taubin_iterations` λ|μ pairs), which keeps the volume;
//   7. quadric edge-collapse decimation to about `target_triangles` (decimate.hpp: stays a closed
//      manifold, flips no triangle).
// All lengths are in the units of the input meshes.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anatomy/voxel_ops.hpp"
#include "core/grid.hpp"
#include "core/mesh.hpp"

namespace aiw {

struct WrapOptions {
  double offset = 4.0;           // distance of the skin outside the closed union
  double close_radius = 6.0;     // closing radius; 0: none
  int resolution = 384;          // fine voxels along the longest axis of the union's bounding box
  double smoothing = 0.0;        // Gaussian σ of the field; 0: automatic, max(one fine voxel, offset / 2)
  int target_triangles = 20000;  // decimate to about this many triangles; 0: keep the dense surface
  int taubin_iterations = 10;
  bool fill_cavities = true;
  int threads = 0;  // 0: one per hardware thread
};

// A solid (occupancy) on a cubic grid, as built by solid_of_meshes.
struct SolidGrid {
  GridSpec grid;
  VoxelBlock block;
  std::vector<uint8_t> solid;
};

// The union of the meshes' occupancies (voxelize_occupancy, each mesh on its own sub-block of the same
// lattice) on a grid of cubic voxels of width `voxel` covering the union's bounding box plus `pad` on
// every side. Throws aiw::Error(Input) for no triangles or a grid too large (more than kMaxGridDim
// voxels along an axis, or over 2^31 voxels).
SolidGrid solid_of_meshes(const std::vector<TriMesh>& meshes, double voxel, double pad, int threads = 0);

// Steps 4-6 above for a solid: the surface at distance `offset` outside it (negative: inside), field
// blurred by σ = `smoothing` (units), sampled every `step` units (>= the voxel width / 4).
TriMesh surface_of_solid(const SolidGrid& solid, double offset, double smoothing, double step, int taubin_iterations,
                         int threads = 0);

struct WrapResult {
  TriMesh mesh;
  nlohmann::json report;  // grid, voxel counts, step, triangles, topology, volume, area, timings
};

// Steps 1-7. `log`, when given, receives one line per stage. Throws aiw::Error(Input) for no input
// triangles or bad options, and Error(Internal) if the result is not a closed manifold.
WrapResult wrap_meshes(const std::vector<TriMesh>& meshes, const WrapOptions& options,
                       const std::function<void(const std::string&)>& log = {});

}  // namespace aiw
