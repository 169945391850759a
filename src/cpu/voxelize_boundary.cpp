// Stage 1a, boundary voxels (voxelize.hpp): conservative triangle/box overlap by the separating-axis
// test of Akenine-Möller (2001), in exact int64 lattice arithmetic.
//
// A voxel (x,y,z) is the closed lattice box [64x, 64x+64] × [64y, 64y+64] × [64z, 64z+64]. The
// triangle and the box overlap iff no axis among {x, y, z, normal, edge_i × x/y/z} separates them
// strictly; touching is overlap. The loops only enumerate candidates: the voxels of the triangle's
// bounding box (this IS the test on the 3 box axes), and per column along the normal's dominant axis
// only the voxels whose box meets the triangle's plane (a range, computed exactly). Each candidate
// is then decided by triangle_overlaps_box, so the result is independent of how it was enumerated.
#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"
#include "cpu/voxelize.hpp"

namespace aiw {

namespace {

constexpr int64_t W = kLatticeUnits;  // voxel width in lattice units

int64_t dot(const glm::i64vec3& a, const glm::i64vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

glm::i64vec3 cross(const glm::i64vec3& a, const glm::i64vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

bool is_zero(const glm::i64vec3& a) { return a.x == 0 && a.y == 0 && a.z == 0; }

// The triangle's extent along one axis, and the box's extent relative to n·(box min corner).
struct AxisProjection {
  glm::i64vec3 axis;
  int64_t tri_lo, tri_hi;  // min/max of axis·v_i
  int64_t box_lo, box_hi;  // min/max of axis·(corner - box min) over the 8 corners
};

AxisProjection project(const LatticeTriangle& t, const glm::i64vec3& n) {
  const int64_t p0 = dot(n, t.v[0]), p1 = dot(n, t.v[1]), p2 = dot(n, t.v[2]);
  AxisProjection p{n, std::min({p0, p1, p2}), std::max({p0, p1, p2}), 0, 0};
  for (int i = 0; i < 3; ++i) {
    p.box_lo += std::min<int64_t>(0, n[i] * W);
    p.box_hi += std::max<int64_t>(0, n[i] * W);
  }
  return p;
}

// A triangle prepared for the SAT test: its lattice bounding box and the 10 non-box axes (the normal
// and the 9 edge × axis products; zero axes, from zero-length edges or zero area, are left out since
// they never separate).
struct SatTriangle {
  glm::i64vec3 lo, hi;  // lattice bounding box
  AxisProjection axes[10];
  int axis_count = 0;
};

SatTriangle prepare(const LatticeTriangle& t) {
  SatTriangle s;
  s.lo = glm::min(t.v[0], glm::min(t.v[1], t.v[2]));
  s.hi = glm::max(t.v[0], glm::max(t.v[1], t.v[2]));
  const glm::i64vec3 e[3] = {t.v[1] - t.v[0], t.v[2] - t.v[1], t.v[0] - t.v[2]};
  const glm::i64vec3 n = cross(e[0], e[1]);
  if (!is_zero(n)) s.axes[s.axis_count++] = project(t, n);
  for (const auto& edge : e)
    for (int k = 0; k < 3; ++k) {
      glm::i64vec3 unit(0);
      unit[k] = 1;
      const glm::i64vec3 axis = cross(edge, unit);
      if (!is_zero(axis)) s.axes[s.axis_count++] = project(t, axis);
    }
  return s;
}

// The decision: does the closed voxel box with lattice min corner `b` overlap the triangle?
bool triangle_overlaps_box(const SatTriangle& s, const glm::i64vec3& b) {
  for (int i = 0; i < 3; ++i)
    if (s.hi[i] < b[i] || s.lo[i] > b[i] + W) return false;
  for (int i = 0; i < s.axis_count; ++i) {
    const AxisProjection& p = s.axes[i];
    const int64_t base = dot(p.axis, b);
    if (p.tri_hi < base + p.box_lo || p.tri_lo > base + p.box_hi) return false;
  }
  return true;
}

// A plane m·p = d that holds the whole triangle, with m nonzero: the normal, or for a zero-area
// triangle any plane through its segment (or point). Only used to enumerate candidates.
struct Plane {
  glm::i64vec3 m;
  int64_t d;
};

Plane containing_plane(const LatticeTriangle& t) {
  glm::i64vec3 m = cross(t.v[1] - t.v[0], t.v[2] - t.v[0]);
  if (is_zero(m)) {
    // collinear: the longest edge gives the line's direction (zero for a point)
    glm::i64vec3 dir(0);
    for (int i = 0; i < 3; ++i) {
      const glm::i64vec3 e = t.v[(i + 1) % 3] - t.v[i];
      if (dot(e, e) > dot(dir, dir)) dir = e;
    }
    int k = 0;  // the axis least aligned with the line: m = dir × axis_k is nonzero
    for (int i = 1; i < 3; ++i)
      if (std::llabs(dir[i]) < std::llabs(dir[k])) k = i;
    glm::i64vec3 unit(0);
    unit[k] = 1;
    m = is_zero(dir) ? glm::i64vec3(0, 0, 1) : cross(dir, unit);
  }
  return {m, dot(m, t.v[0])};
}

// Voxel index range [lo, hi] along one axis whose closed extent meets the lattice interval
// [a, b], clamped to the grid: 64i <= b and 64i + 64 >= a.
void voxel_range(int64_t a, int64_t b, int dim, int64_t& lo, int64_t& hi) {
  lo = std::max<int64_t>(0, ceil_div(a, W) - 1);
  hi = std::min<int64_t>(dim - 1, floor_div(b, W));
}

// Marks every voxel that one triangle overlaps. Enumerates columns along c, the dominant axis of
// the containing plane's normal, and in each column the voxels whose box meets that plane.
void mark_triangle(const GridSpec& grid, const LatticeTriangle& t, std::vector<uint8_t>& flags) {
  const SatTriangle sat = prepare(t);
  int64_t lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    voxel_range(sat.lo[i], sat.hi[i], grid.dims[i], lo[i], hi[i]);
    if (lo[i] > hi[i]) return;
  }
  Plane plane = containing_plane(t);
  int c = 0;
  for (int i = 1; i < 3; ++i)
    if (std::llabs(plane.m[i]) > std::llabs(plane.m[c])) c = i;
  if (plane.m[c] < 0) plane = {-plane.m, -plane.d};
  const int u = (c + 1) % 3, w = (c + 2) % 3;
  const int64_t step = plane.m[c] * W;  // > 0
  glm::i64vec3 b;
  for (int64_t iw = lo[w]; iw <= hi[w]; ++iw) {
    for (int64_t iu = lo[u]; iu <= hi[u]; ++iu) {
      // the plane's projection of the box's u and w extents
      const int64_t bu = iu * W, bw = iw * W;
      const int64_t su0 = plane.m[u] * bu, su1 = plane.m[u] * (bu + W);
      const int64_t sw0 = plane.m[w] * bw, sw1 = plane.m[w] * (bw + W);
      const int64_t uw_lo = std::min(su0, su1) + std::min(sw0, sw1);
      const int64_t uw_hi = std::max(su0, su1) + std::max(sw0, sw1);
      // box meets the plane iff uw_lo + m_c*64*ic <= d <= uw_hi + m_c*64*(ic+1)
      const int64_t c_lo = std::max(lo[c], ceil_div(plane.d - uw_hi, step) - 1);
      const int64_t c_hi = std::min(hi[c], floor_div(plane.d - uw_lo, step));
      b[u] = bu;
      b[w] = bw;
      for (int64_t ic = c_lo; ic <= c_hi; ++ic) {
        b[c] = ic * W;
        if (!triangle_overlaps_box(sat, b)) continue;
        glm::ivec3 voxel;
        voxel[u] = int(iu);
        voxel[w] = int(iw);
        voxel[c] = int(ic);
        flags[size_t(grid.index(voxel.x, voxel.y, voxel.z))] = 1;
      }
    }
  }
}

}  // namespace

void mark_boundary(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, std::vector<uint8_t>& flags,
                   const std::function<void(double)>& progress) {
  check_lattice_bounds(grid, triangles);
  const size_t count = size_t(grid.count());
  if (flags.empty()) flags.assign(count, 0);
  if (flags.size() != count) fail(ErrorKind::Internal, "mark_boundary: the flag grid does not match the GridSpec");
  const size_t report_every = std::max<size_t>(1, triangles.size() / 50);
  for (size_t t = 0; t < triangles.size(); ++t) {
    mark_triangle(grid, triangles[t], flags);
    if (progress && (t + 1) % report_every == 0) progress(double(t + 1) / double(triangles.size()));
  }
  if (progress) progress(1.0);
}

}  // namespace aiw
