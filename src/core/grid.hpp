// GridSpec: the cubic voxel grid of a bind (docs/method.md, "Stage 1: voxelization"), and the integer lattice that all
// voxelization decisions are made on.
//
// Voxel (x,y,z) covers [origin + (x,y,z)*width, origin + (x+1,y+1,z+1)*width). Its linear index is
// x + dims.x*(y + dims.y*z). `resolution` voxels span the longest axis of the mesh's bounding box,
// with `kGridMargin` extra voxels on every side so that no surface touches the grid's border.
//
// Voxelization snaps vertices to a lattice of kLatticeUnits points per voxel width (snap_to_lattice)
// and then decides overlap and inside/outside in exact integer arithmetic, so the result does not
// depend on the floating-point behaviour of the device that runs it.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>

#include "core/shared_constants.h"

namespace aiw {

enum class VoxelClass : uint8_t { Exterior = 0, Interior = 1, Boundary = 2 };

constexpr int kGridMargin = 2;
constexpr int64_t kLatticeUnits = kLatticeUnitsPerVoxel;  // lattice points per voxel width (int64 arithmetic)
constexpr int kMaxResolution = 2048;                      // keeps every lattice product inside int64 (see voxelize.hpp)

struct GridSpec {
  glm::dvec3 origin{0.0};  // min corner of voxel (0,0,0), in mesh units
  double width = 1.0;      // voxel width w, in mesh units
  glm::ivec3 dims{0};      // voxels per axis

  int64_t count() const { return int64_t(dims.x) * dims.y * dims.z; }
  int64_t index(int x, int y, int z) const { return x + int64_t(dims.x) * (y + int64_t(dims.y) * z); }
  glm::ivec3 coord(int64_t i) const {
    const int x = int(i % dims.x);
    const int64_t yz = i / dims.x;
    return {x, int(yz % dims.y), int(yz / dims.y)};
  }
  bool contains(const glm::ivec3& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < dims.x && c.y < dims.y && c.z < dims.z;
  }
  glm::dvec3 center(const glm::ivec3& c) const { return origin + (glm::dvec3(c) + 0.5) * width; }
  // The voxel that holds point p (may lie outside the grid; check with contains()). Each coordinate is
  // clamped to -1..dims, one voxel beyond the grid, so a point far away or NaN (a joint of a broken rig)
  // gives a voxel that contains() rejects, never an out-of-range conversion to int.
  glm::ivec3 voxel_of(const glm::dvec3& p) const {
    const glm::dvec3 f = glm::floor((p - origin) / width);
    glm::ivec3 c;
    for (int a = 0; a < 3; ++a) c[a] = f[a] >= 0 ? (f[a] < dims[a] ? int(f[a]) : dims[a]) : -1;
    return c;
  }
  // Lattice coordinates of p: round((p - origin) / width * kLatticeUnits), per axis.
  glm::i64vec3 snap(const glm::dvec3& p) const;
};

// The grid for a bounding box: `resolution` voxels along its longest axis, plus kGridMargin on each
// side. Throws aiw::Error(Input) for an empty/degenerate box and Error(Usage) for a resolution
// outside [8, kMaxResolution].
GridSpec make_grid(const glm::dvec3& bbox_min, const glm::dvec3& bbox_max, int resolution);

}  // namespace aiw
