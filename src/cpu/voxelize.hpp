// Voxelization of a triangle mesh on a GridSpec (docs/method.md, "Stage 1: voxelization"): the CPU reference.
//
// This file is the specification that the GPU voxelizer must match bit for bit. Every vertex is
// snapped once, on the host, to the integer lattice of kLatticeUnits points per voxel width
// (GridSpec::snap); from then on every decision is made in exact int64 arithmetic, with no
// floating point, and every result is built only with OR and integer addition into the grid, so
// it does not depend on the order of the triangles (a parallel version gives the same grid).
//
// Stage 1a, boundary (mark_boundary): a voxel is Boundary when its CLOSED box overlaps a triangle,
// decided by the separating-axis test of Akenine-Möller, "Fast 3D triangle-box overlap testing"
// (2001): the 3 box axes, the triangle normal and the 9 cross products edge × box axis. Touching
// counts as overlap (a triangle lying in a voxel face marks the voxels on both sides), which is
// what conservative rasterization means (Schwarz & Seidel 2010). Zero-area triangles still mark
// the voxels that their segment or point touches (the 13 axes stay exact for them).
//
// Stage 1b, interior (interior_votes): a winding-number fill voted over three axes, robust to open
// holes, overlapping parts, duplicated and inverted triangles (plain parity is not).
//   For each axis a and each column of voxel centres parallel to a, every triangle whose
//   projection onto the plane ⟂ a contains the column counts one crossing, signed by the
//   triangle's orientation seen along +a: s = +1 where its normal's a-component is negative (the
//   ray along +a enters through its front), −1 where positive; triangles edge-on to a are skipped.
//   Containment uses exact edge functions with a symbolic perturbation of the column centre,
//   c + (ε, ε²) in the projected plane, so a column through an edge shared by two triangles is
//   counted by exactly one of them and a column through a vertex is counted once.
//   The crossing's coordinate along a is an exact rational (barycentric numerators / 2D area); it
//   adds s to the first voxel whose centre lies strictly beyond it. W(k), the prefix sum along the
//   column, is the winding number seen by the ray from −∞ up to voxel k's centre, and W(k) − total
//   the one seen by the ray from +∞. Along axis a a voxel is "inside" iff BOTH are nonzero:
//       W(k) != 0  and  W(k) != total(column).
//   A closed, outward-facing mesh gives W = +1 inside and 0 outside (total 0); an inverted mesh
//   gives −1; duplicated triangles ±2; overlapping closed parts add up (nonzero in the union, if
//   all are oriented the same way). A hole or a flipped triangle fools only the rays
//   that pass through it, and only on one side, so that axis calls the voxel outside and the other
//   two axes outvote it: a voxel is Interior when at least 2 of the 3 axes call it inside.
//
// Bounded triangles. snap_triangles splits every triangle until none extends more than
// kMaxTriangleExtent lattice units (64 voxel widths) along any axis: each edge longer than that along
// some axis is cut at its midpoint rounded down to the lattice, a point that depends only on the edge,
// so two triangles that share an edge cut it alike and a closed mesh stays closed. The pieces deviate
// from the snapped triangle by at most half a lattice unit per axis (1/128 voxel). The GPU voxelizer
// needs the bound for exact 32-bit arithmetic (src/gpu/voxelize_gpu.hpp); the CPU does not rely on it.
//
// Memory. voxelize_skin_bricks works off the grid in slabs of whole brick layers along z and keeps
// only the bricks that hold a non-exterior voxel (core/voxel_bricks.hpp), so what it holds grows with
// the body, not the box: one slab's dense arrays, two int32 per (x, y) column and the bricks. On a slab
// the boundary and the x and y windings are the whole grid's restricted to it (its columns along x and
// y lie in it whole); along z each column carries its winding from one slab to the next and knows its
// total from a first pass over all triangles (ZColumns), so the slabs give exactly voxelize_skin.
//
// Integer bounds (why int64 is enough). make_grid gives at most kMaxResolution + 2*kGridMargin =
// 2052 voxels per axis (a hand-made GridSpec may have up to kMaxGridDim), so grid lattice
// coordinates lie in [0, 2^18). snap_triangles
// accepts vertices with |coordinate| <= kLatticeLimit = 2^19 (the mesh may stick out of the grid)
// and throws otherwise. Then: edges < 2^20; triangle normals (cross products) < 2^41; a normal
// dotted with a vertex < 3·2^60, with a box corner < 2^61, and their differences < 5·2^60 < 2^63;
// edge × axis projections < 2^41; the 2D area A and edge functions < 2^41; the crossing numerator
// Σ λ_i a_i <= A·2^19 < 2^60. Per-column winding sums are int32 (at most one crossing per
// triangle). mark_boundary and interior_votes check both bounds on entry (check_lattice_bounds).
#pragma once
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <vector>

#include "core/grid.hpp"
#include "core/mesh.hpp"
#include "core/voxel_bricks.hpp"

namespace aiw {

// Largest extent of a snapped triangle along any axis, in lattice units (see "Bounded triangles").
constexpr int64_t kMaxTriangleExtent = int64_t(1) << 12;
// Largest |lattice coordinate| a vertex may have (see the bounds above).
constexpr int64_t kLatticeLimit = int64_t(1) << 19;
// Largest number of voxels along one grid axis: the grid must fit in [0, 2^18) lattice units.
constexpr int kMaxGridDim = int((int64_t(1) << 18) / kLatticeUnits - 1);
static_assert(kMaxResolution + 2 * kGridMargin <= kMaxGridDim, "make_grid's grids must meet the int64 bounds above");

// A triangle with its vertices on the lattice: lattice point L is at origin + L/kLatticeUnits*width.
struct LatticeTriangle {
  glm::i64vec3 v[3];
};

// Integer division rounding toward −∞ (b > 0). C++ and GLSL `/` truncate toward zero, so the GPU
// version must use the same helper to land on the same voxel for negative numerators.
constexpr int64_t floor_div(int64_t a, int64_t b) { return a / b - ((a % b != 0 && a < 0) ? 1 : 0); }
constexpr int64_t ceil_div(int64_t a, int64_t b) { return -floor_div(-a, b); }

// Throws Error(Internal) unless every grid dimension is in [1, kMaxGridDim] and every coordinate of
// every triangle is within ±kLatticeLimit: the precondition of mark_boundary and interior_votes
// (make_grid and snap_triangles guarantee it).
void check_lattice_bounds(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles);

// Snaps every triangle of `mesh` to the lattice of `grid`, in the mesh's order, split into pieces of
// at most kMaxTriangleExtent per axis (see "Bounded triangles"; the pieces of one triangle follow each
// other). Drops triangles whose three indices are not distinct (they name no surface); keeps zero-area
// ones. Throws Error(Input) for an index past the vertices or a vertex more than kLatticeLimit lattice
// units from the grid origin (a mesh far outside the skin).
std::vector<LatticeTriangle> snap_triangles(const GridSpec& grid, const TriMesh& mesh);

// Stage 1a: sets flags[i] = 1 for every voxel whose closed box overlaps a triangle (the SAT test
// above; touching counts). Never clears a flag, so several meshes can be ORed into one grid.
// `flags` is zero-filled to grid.count() when empty and must otherwise have that size.
void mark_boundary(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, std::vector<uint8_t>& flags,
                   const std::function<void(double)>& progress = {});

// Stage 1b: for every voxel, the number of axes (0..3) whose two rays both see a nonzero winding
// at the voxel centre (the rule above). Size grid.count().
std::vector<uint8_t> interior_votes(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles,
                                    const std::function<void(double)>& progress = {});

// The two winding numbers of one axis (0, 1, 2 = x, y, z) at every voxel centre, before the vote;
// for tests, and to compare a GPU version stage by stage (full-grid int32: keep grids small).
// from_below[i] = W(k), the signed crossings between −∞ and the centre; from_above[i] = W(k) − total,
// minus the signed crossings between the centre and +∞. A crossing counts +1 where the triangle
// faces −axis (the ray along +axis enters through its front) and −1 where it faces +axis, so for a
// closed mesh both equal its winding number: +1 inside an outward-facing mesh, 0 outside.
struct AxisWinding {
  std::vector<int32_t> from_below, from_above;
};
AxisWinding axis_winding(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int axis);

// The z axis's winding per (x, y) column (index x + dims.x * y), carried across slabs: `below` is
// W at the first voxel of the next slab (0 before the first), `total` the sum of all of the column's
// crossings (z_columns computes it, over every triangle).
struct ZColumns {
  std::vector<int32_t> below, total;
};
ZColumns z_columns(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles);

// The voxels z0 <= z < z1 of `grid` as a grid of their own, with `triangles` (whole-grid lattice) shifted
// along z into its lattice: what the per-slab boundary and x/y sweeps work on.
struct Slab {
  GridSpec grid;
  std::vector<LatticeTriangle> triangles;
};
Slab slab_of(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int z0, int z1);

// Stage 1b on one slab of the grid, the voxels with z0 <= z < z1 (slab-local index x + dims.x * (y +
// dims.y * (z - z0))): interior_votes' values there. Call for consecutive slabs from z0 = 0 upwards
// with the same `columns`, whose `below` it advances. `triangles` (whole-grid lattice) must hold every
// triangle that reaches lattice z in [64 (z0 - 1), 64 (z1 + 1)], and for z0 = 0 also every one below;
// more do no harm.
std::vector<uint8_t> slab_votes(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int z0, int z1,
                                ZColumns& columns);

// Whether the crossing-count rule calls a voxel with `votes` axes Interior (votes >= 2).
constexpr bool interior_by_votes(uint8_t votes) { return votes >= 2; }

// Classifies every voxel of `grid` against the skin: Boundary where mark_boundary hits, else
// Interior where interior_by_votes, else Exterior. Size grid.count(). `progress`, when given, is
// called with a fraction in [0, 1] every few percent of the work (and with 1 at the end).
std::vector<VoxelClass> voxelize_skin(const GridSpec& grid, const TriMesh& skin,
                                      const std::function<void(double)>& progress = {});

// The same classes as voxelize_skin, stored as bricks (core/voxel_bricks.hpp), computed slab by slab
// (see "Memory") with at most `slab_voxels` voxels per slab (and at least one brick layer).
constexpr uint64_t kCpuSlabVoxels = uint64_t(1) << 24;
VoxelBricks voxelize_skin_bricks(const GridSpec& grid, const TriMesh& skin,
                                 const std::function<void(double)>& progress = {},
                                 uint64_t slab_voxels = kCpuSlabVoxels);

// Voxels along z of the slabs of a grid with `dims`: whole brick layers, as many as `slab_voxels` allows
// (at least one, at most the grid's).
int slab_depth(const glm::ivec3& dims, uint64_t slab_voxels);

// An occupancy kept on its mesh's window of the grid (see mesh_window below) rather than the whole
// grid: what a bind with many small bone and muscle meshes on a large grid needs.
struct WindowOccupancy {
  glm::ivec3 first{0};          // the window's voxel (0, 0, 0) in the whole grid
  glm::ivec3 dims{0};           // 0 when the mesh misses the grid (nothing is occupied)
  std::vector<uint8_t> values;  // 1 where occupied, per window voxel, x fastest

  // f(whole-grid linear index) for every occupied voxel, in increasing index order.
  template <class F>
  void for_each_occupied(const GridSpec& grid, F&& f) const {
    size_t k = 0;
    for (int z = 0; z < dims.z; ++z)
      for (int y = 0; y < dims.y; ++y) {
        const int64_t row = grid.index(first.x, first.y + y, first.z + z);
        for (int x = 0; x < dims.x; ++x, ++k)
          if (values[k]) f(row + x);
      }
  }
  // The whole grid's array: the window's values in place, zeros elsewhere.
  std::vector<uint8_t> whole(const GridSpec& grid) const;
};

// Occupancy of a closed (or nearly closed) mesh such as a bone or a muscle on the skin's grid:
// 1 where the mesh would classify the voxel Boundary or Interior, else 0. Computed on the mesh's
// window only, with exactly the whole grid's result there (zeros outside it).
WindowOccupancy voxelize_occupancy_window(const GridSpec& grid, const TriMesh& mesh);
// The same as a whole-grid array (size grid.count()).
std::vector<uint8_t> voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh);

// The part of `grid` that lattice triangles can affect: every voxel whose box one touches (their
// lattice bounding box, one voxel more on each side, clipped to the grid) — so every voxel that
// mark_boundary marks and every centre between two of their crossings. On it, as a grid of its own
// with the triangles shifted by -kLatticeUnits * first (exact integers), mark_boundary and
// interior_votes give exactly the whole grid's values there, and zeros lie outside it: along a
// clipped side the window ends where the grid does, elsewhere no crossing lies beyond it.
struct GridWindow {
  GridSpec grid;                           // the window (dims 0 when the triangles miss the grid)
  glm::ivec3 first{0};                     // its voxel (0, 0, 0) in the whole grid
  std::vector<LatticeTriangle> triangles;  // in the window's lattice
  bool empty() const { return grid.count() == 0; }
};
GridWindow mesh_window(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles);

}  // namespace aiw
