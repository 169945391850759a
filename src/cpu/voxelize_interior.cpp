// Stage 1b, interior votes (voxelize.hpp): signed crossing counts along columns of voxel centres,
// per axis, in exact int64 lattice arithmetic; an axis votes "inside" where the winding number of
// the ray from −∞ and of the ray from +∞ are both nonzero.
//
// For axis a the projected plane has coordinates (u, w) = (a+1, a+2) mod 3, so the projected signed
// area of a triangle is the a-component of its normal (v1−v0)×(v2−v0). Voxel centres are at lattice
// 64i + 32. To bound memory, an axis is processed in bands of rows along a "band axis" ≠ a; every
// band loops over all triangles and keeps the columns inside it. Crossings are only ever added, so
// neither the band split nor the triangle order changes the result.
#include <algorithm>

#include "core/error.hpp"
#include "cpu/voxelize.hpp"

namespace aiw {

namespace {

constexpr int64_t W = kLatticeUnits;             // voxel width in lattice units
constexpr int64_t kHalf = kLatticeUnits / 2;     // voxel centre offset
constexpr size_t kBandBytes = size_t(16) << 20;  // per-band winding buffer budget (4 Mi voxels)

struct Point2 {
  int64_t x, y;
};

int64_t cross2(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Whether the perturbed point c + (ε, ε²) lies strictly left of the directed edge p → q, given
// e = cross2(p, q, c). On the edge's line (e == 0) the perturbation decides: for a shared edge,
// traversed in opposite directions by its two counter-clockwise triangles, exactly one says yes.
bool left_of_perturbed(int64_t e, const Point2& p, const Point2& q) {
  if (e != 0) return e > 0;
  const int64_t dx = q.x - p.x, dy = q.y - p.y;
  if (dy != 0) return dy < 0;
  return dx > 0;
}

// One triangle projected along axis a, counter-clockwise, with its heights along a.
struct ProjectedTriangle {
  Point2 p[3];
  int64_t h[3];
  int64_t area;  // > 0, twice the projected area
  int sign;      // +1 when the triangle faces −a (a ray along +a enters through its front), else −1
};

// Projects t along axis a; false when it is edge-on (zero projected area).
bool project(const LatticeTriangle& t, int a, ProjectedTriangle& out) {
  const int u = (a + 1) % 3, w = (a + 2) % 3;
  for (int i = 0; i < 3; ++i) {
    out.p[i] = {t.v[i][u], t.v[i][w]};
    out.h[i] = t.v[i][a];
  }
  out.area = cross2(out.p[0], out.p[1], out.p[2]);
  if (out.area == 0) return false;
  // area is the a-component of the normal: negative where the triangle faces −a
  out.sign = out.area < 0 ? 1 : -1;
  if (out.area < 0) {
    std::swap(out.p[1], out.p[2]);
    std::swap(out.h[1], out.h[2]);
    out.area = -out.area;
  }
  return true;
}

// If the column through c crosses the triangle (perturbed containment), the index of the first voxel
// whose centre lies strictly beyond the crossing, i.e. the smallest k with 64k + 32 > num/area;
// else false.
bool crossing_voxel(const ProjectedTriangle& t, const Point2& c, int64_t& k) {
  const int64_t l0 = cross2(t.p[1], t.p[2], c);  // barycentric numerators, l0 + l1 + l2 = area
  const int64_t l1 = cross2(t.p[2], t.p[0], c);
  const int64_t l2 = cross2(t.p[0], t.p[1], c);
  if (!left_of_perturbed(l0, t.p[1], t.p[2]) || !left_of_perturbed(l1, t.p[2], t.p[0]) ||
      !left_of_perturbed(l2, t.p[0], t.p[1]))
    return false;
  const int64_t num = l0 * t.h[0] + l1 * t.h[1] + l2 * t.h[2];  // crossing height = num / area
  k = floor_div(num - kHalf * t.area, W * t.area) + 1;
  return true;
}

// Column index range [lo, hi] whose centres 64i + 32 lie in [a, b], clamped to [0, dim).
void centre_range(int64_t a, int64_t b, int64_t dim, int64_t& lo, int64_t& hi) {
  lo = std::max<int64_t>(0, ceil_div(a - kHalf, W));
  hi = std::min<int64_t>(dim - 1, floor_div(b - kHalf, W));
}

// The winding buffers of one band: rows [b0, b1) along the band axis, every voxel of them.
struct Band {
  int a, u, w, band_axis;
  int64_t b0, b1;
  glm::i64vec3 dims;           // the band's voxel dims (dims[band_axis] = b1 − b0)
  std::vector<int32_t> delta;  // per voxel, band-local linear index
  std::vector<int32_t> total;  // per column, indexed by column_of

  int64_t local_index(const glm::i64vec3& c) const { return c.x + dims.x * (c.y + dims.y * c.z); }
  // Columns are numbered by their two non-a coordinates, lower axis first.
  int64_t column_of(const glm::i64vec3& c) const {
    const int lo = a == 0 ? 1 : 0, hi = a == 2 ? 1 : 2;
    return c[lo] + dims[lo] * c[hi];
  }
};

// Calls f(iu, iw, k, sign) for every column (iu, iw) of the grid along axis a that crosses the
// triangle, k being crossing_voxel's (unclamped), the column's u range limited to [u_lo, u_hi] and its
// w range to [w_lo, w_hi].
template <class F>
void for_each_crossing(const GridSpec& grid, const LatticeTriangle& tri, int a, F&& f, int64_t u_lo = 0,
                       int64_t u_hi = INT64_MAX, int64_t w_lo = 0, int64_t w_hi = INT64_MAX) {
  ProjectedTriangle t;
  if (!project(tri, a, t)) return;
  const int u = (a + 1) % 3, w = (a + 2) % 3;
  const int64_t min_u = std::min({t.p[0].x, t.p[1].x, t.p[2].x}), max_u = std::max({t.p[0].x, t.p[1].x, t.p[2].x});
  const int64_t min_w = std::min({t.p[0].y, t.p[1].y, t.p[2].y}), max_w = std::max({t.p[0].y, t.p[1].y, t.p[2].y});
  int64_t lo_u, hi_u, lo_w, hi_w;
  centre_range(min_u, max_u, grid.dims[u], lo_u, hi_u);
  centre_range(min_w, max_w, grid.dims[w], lo_w, hi_w);
  lo_u = std::max(lo_u, u_lo), hi_u = std::min(hi_u, u_hi);
  lo_w = std::max(lo_w, w_lo), hi_w = std::min(hi_w, w_hi);
  for (int64_t iw = lo_w; iw <= hi_w; ++iw)
    for (int64_t iu = lo_u; iu <= hi_u; ++iu) {
      int64_t k;
      if (crossing_voxel(t, {iu * W + kHalf, iw * W + kHalf}, k)) f(iu, iw, k, t.sign);
    }
}

// Adds one triangle's crossings to the columns of the band.
void add_crossings(const GridSpec& grid, const LatticeTriangle& tri, Band& band) {
  const int64_t dim_a = grid.dims[band.a];
  const bool band_is_u = band.band_axis == band.u;
  const int64_t u_lo = band_is_u ? band.b0 : 0, u_hi = band_is_u ? band.b1 - 1 : INT64_MAX;
  const int64_t w_lo = band_is_u ? 0 : band.b0, w_hi = band_is_u ? INT64_MAX : band.b1 - 1;
  for_each_crossing(
      grid, tri, band.a,
      [&](int64_t iu, int64_t iw, int64_t k, int sign) {
        glm::i64vec3 local;
        local[band.u] = iu;
        local[band.w] = iw;
        local[band.band_axis] -= band.b0;
        local[band.a] = std::max<int64_t>(k, 0);
        band.total[size_t(band.column_of(local))] += sign;
        if (k < dim_a) band.delta[size_t(band.local_index(local))] += sign;
      },
      u_lo, u_hi, w_lo, w_hi);
}

// Prefix-sums every column of the band (in memory order, a running sum per column) and calls
// visit(grid index, W, total) for every voxel of the band.
template <class Visit>
void sweep_band(const GridSpec& grid, const Band& band, Visit&& visit) {
  std::vector<int32_t> winding(band.total.size(), 0);
  const int64_t lx = band.dims.x, ly = band.dims.y, lz = band.dims.z;
  int64_t local = 0;
  for (int64_t z = 0; z < lz; ++z)
    for (int64_t y = 0; y < ly; ++y) {
      glm::i64vec3 row(0, y, z);
      // along a row x varies: the column is fixed for a = x, else it steps by one
      const int64_t col0 = band.column_of(row), col_step = band.a == 0 ? 0 : 1;
      row[band.band_axis] += band.b0;
      const int64_t global0 = grid.index(0, int(row.y), int(row.z));
      for (int64_t x = 0; x < lx; ++x, ++local) {
        const size_t col = size_t(col0 + col_step * x);
        const int32_t wnd = winding[col] += band.delta[size_t(local)];
        visit(size_t(global0 + x), wnd, band.total[col]);
      }
    }
}

// Computes the winding of axis a band by band and calls visit(grid index, W, total) for every voxel.
// `progress` gets the fraction of this axis done.
template <class Visit>
void sweep_axis(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int a,
                const std::function<void(double)>& progress, Visit&& visit) {
  const glm::i64vec3 dims(grid.dims);
  const int band_axis = a == 2 ? 1 : 2;
  const int64_t row_voxels = grid.count() / dims[band_axis];
  const int64_t rows_per_band = std::max<int64_t>(1, int64_t(kBandBytes / sizeof(int32_t)) / row_voxels);
  const size_t report_every = std::max<size_t>(1, triangles.size() / 16);
  for (int64_t b0 = 0; b0 < dims[band_axis]; b0 += rows_per_band) {
    Band band{a, (a + 1) % 3, (a + 2) % 3, band_axis, b0, std::min(dims[band_axis], b0 + rows_per_band), dims, {}, {}};
    band.dims[band_axis] = band.b1 - band.b0;
    const int64_t band_voxels = band.dims.x * band.dims.y * band.dims.z;
    band.delta.assign(size_t(band_voxels), 0);
    band.total.assign(size_t(band_voxels / band.dims[a]), 0);
    for (size_t t = 0; t < triangles.size(); ++t) {
      add_crossings(grid, triangles[t], band);
      if (progress && (t + 1) % report_every == 0)
        progress((b0 + double(band.b1 - b0) * double(t + 1) / double(triangles.size())) / double(dims[band_axis]));
    }
    sweep_band(grid, band, visit);
    if (progress) progress(double(band.b1) / double(dims[band_axis]));
  }
}

}  // namespace

std::vector<uint8_t> interior_votes(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles,
                                    const std::function<void(double)>& progress) {
  check_lattice_bounds(grid, triangles);
  std::vector<uint8_t> votes(size_t(grid.count()), 0);
  for (int a = 0; a < 3; ++a) {
    std::function<void(double)> axis_progress;
    if (progress) axis_progress = [&progress, a](double f) { progress((a + f) / 3.0); };
    sweep_axis(grid, triangles, a, axis_progress, [&votes](size_t i, int32_t wnd, int32_t total) {
      if (wnd != 0 && wnd != total) ++votes[i];
    });
  }
  return votes;
}

AxisWinding axis_winding(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int axis) {
  check_lattice_bounds(grid, triangles);
  if (axis < 0 || axis > 2) fail(ErrorKind::Internal, "axis_winding: the axis must be 0, 1 or 2");
  AxisWinding out{std::vector<int32_t>(size_t(grid.count()), 0), std::vector<int32_t>(size_t(grid.count()), 0)};
  sweep_axis(grid, triangles, axis, {}, [&out](size_t i, int32_t wnd, int32_t total) {
    out.from_below[i] = wnd;
    out.from_above[i] = wnd - total;
  });
  return out;
}

ZColumns z_columns(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles) {
  check_lattice_bounds(grid, triangles);
  const size_t columns = size_t(grid.dims.x) * size_t(grid.dims.y);
  ZColumns z{std::vector<int32_t>(columns, 0), std::vector<int32_t>(columns, 0)};
  for (const LatticeTriangle& t : triangles)
    for_each_crossing(grid, t, 2,
                      [&](int64_t x, int64_t y, int64_t, int sign) { z.total[size_t(x + grid.dims.x * y)] += sign; });
  return z;
}

Slab slab_of(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int z0, int z1) {
  Slab slab{grid, triangles};
  slab.grid.dims.z = z1 - z0;
  slab.grid.origin.z += double(z0) * grid.width;
  for (auto& t : slab.triangles)
    for (auto& v : t.v) v.z -= W * z0;
  return slab;
}

std::vector<uint8_t> slab_votes(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles, int z0, int z1,
                                ZColumns& columns) {
  check_lattice_bounds(grid, triangles);
  if (z0 < 0 || z1 > grid.dims.z || z0 >= z1) fail(ErrorKind::Internal, "slab_votes: the slab is outside the grid");
  const int64_t nx = grid.dims.x, ny = grid.dims.y, layer = nx * ny;
  std::vector<uint8_t> votes(size_t(layer * (z1 - z0)), 0);
  // x and y: the slab holds whole columns; it is a grid of its own, with the triangles shifted along z.
  const Slab slab = slab_of(grid, triangles, z0, z1);
  for (int a = 0; a < 2; ++a)
    sweep_axis(slab.grid, slab.triangles, a, {}, [&votes](size_t i, int32_t wnd, int32_t total) {
      if (wnd != 0 && wnd != total) ++votes[i];
    });
  // z: the crossings whose voxel lies in the slab, on top of the winding carried from below.
  std::vector<int32_t> delta(votes.size(), 0);
  for (const LatticeTriangle& t : triangles)
    for_each_crossing(grid, t, 2, [&](int64_t x, int64_t y, int64_t k, int sign) {
      k = std::max<int64_t>(k, 0);
      if (k >= z0 && k < z1) delta[size_t(x + nx * y + layer * (k - z0))] += sign;
    });
  for (int64_t k = 0, i = 0; k < z1 - z0; ++k)  // layer by layer, in memory order
    for (int64_t col = 0; col < layer; ++col, ++i) {
      const int32_t wnd = columns.below[size_t(col)] += delta[size_t(i)];
      if (wnd != 0 && wnd != columns.total[size_t(col)]) ++votes[size_t(i)];
    }
  return votes;
}

}  // namespace aiw
